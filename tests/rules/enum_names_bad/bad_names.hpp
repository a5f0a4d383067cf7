// The enum-name check's own subject (never compiled): every table here is
// wrong in one way the check must see.
enum class Swapped { Alpha = 0, Beta, Gamma };
inline constexpr const char* kSwappedNames[] = {"alpha", "gamma", "beta"};

// An enumerator added after the one a static_assert would name.
enum class Appended { Alpha = 0, Beta, Gamma };
inline constexpr const char* kAppendedNames[] = {"alpha", "beta"};

enum class Misspelt { BufferTooSmall = 0 };
inline constexpr const char* kMisspeltNames[] = {"buffer-to-small"};

enum class Sparse { Alpha = 0, Beta = 4 };
inline constexpr const char* kSparseNames[] = {"alpha", "beta"};

inline constexpr const char* kOrphanNames[] = {"orphan"};
