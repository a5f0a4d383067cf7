"""The verdict of a rule check's own test (--expect-violations): the check
run on a deliberately bad subject must fail with exit 1; anything else means
the check is broken."""


def expect_violations(rc, caught, missed):
    """rc: the check's exit code on the bad subject. Prints `caught` and
    returns 0 when it failed as it must (1), else prints `missed` and
    returns 1 (a usage error, 2, is a miss too)."""
    if rc == 1:
        print(caught)
        return 0
    print(missed)
    return 1
