// Prints the widest x86-64 level this machine runs (configure time, TUMBLE_ISA=auto).
#include <cstdio>
int main() {
  __builtin_cpu_init();
  const char* level = __builtin_cpu_supports("x86-64-v4")   ? "x86-64-v4"
                      : __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3"
                                                            : "x86-64";
  std::printf("%s", level);
}
