// Never built by default: the layering test builds it and expects the compiler to fail,
// because barn_teb (which this links) cannot see envs/planning/dwa/trajectory_planner.h.
#include "envs/planning/dwa/trajectory_planner.h"

int main() { return 0; }
