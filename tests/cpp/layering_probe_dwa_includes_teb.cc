// Never built by default: the layering test builds it and expects the compiler to fail,
// because barn_dwa (which this links) cannot see envs/planning/teb/teb_local_planner.h.
#include "envs/planning/teb/teb_local_planner.h"

int main() { return 0; }
