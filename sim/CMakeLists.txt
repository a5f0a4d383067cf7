# The ground simulation harness (host only; independent of fsw/).
