// Never built by default: the layering test builds it and expects the compiler to fail,
// because barn_robot (which this links) cannot see the faces layer above it.
#include "envs/faces/env_spec.h"

int main() { return 0; }
