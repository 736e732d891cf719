// Compiles: the same probe including a header of the library it does link (the control for
// log_includes_case.cpp).
#include "log/log_types.h"
int main() { return static_cast<int>(tumble::LogStorage::lossless); }
