// Must not compile: this probe links what tumble-analyze links (every analysis library), and no
// analysis library links the case library: the analysis reads the log, never the case
// (tests/CMakeLists.txt, "layers").
#include "case/case.h"
int main() { return 0; }
