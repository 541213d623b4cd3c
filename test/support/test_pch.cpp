// The translation unit that builds the tests' precompiled header (test/CMakeLists.txt,
// fullact_test_pch); it has no code of its own.
