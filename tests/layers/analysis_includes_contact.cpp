// Must not compile: the analysis takes its conductances from the log's thermal model
// (physics/heat_model.h) and the laws from the lowest physics, never from the simulator's contact
// library (tests/CMakeLists.txt, "layers").
#include "contact/contact_law.h"
int main() { return 0; }
