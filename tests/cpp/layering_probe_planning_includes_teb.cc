// Never built by default: the layering test builds it and expects the compiler to fail,
// because barn_planning (which this links) cannot see envs/planning/teb/timed_elastic_band.h.
#include "envs/planning/teb/timed_elastic_band.h"

int main() { return 0; }
