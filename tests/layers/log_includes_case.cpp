// Must not compile: this probe links the log library only, and the log library does not link the
// case library, so "case/case.h" is on no include path it sees (tests/CMakeLists.txt, "layers").
#include "case/case.h"
int main() { return 0; }
