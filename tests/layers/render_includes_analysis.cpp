// Must not compile: this probe links what tumble-render links, which is nothing of analysis/ (the
// renderer selects frames and populations through sim/selection, below both programs).
#include "pipeline/analyze_logs.h"
int main() { return 0; }
