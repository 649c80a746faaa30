// thicket-simplify's way out (see main.cpp): anything it does not do itself is done by
// thicket-engine, executed in its place with the same arguments.
#pragma once

namespace thicket::hybrid::lean {

// Remembers the process's arguments for hand_over_to_engine (main calls it first).
void remember_arguments(int argc, char** argv);

// Executes thicket-engine (beside this program, or where `cmake --install` puts it) with the
// remembered arguments; returns only by exiting with 1 when it cannot.
[[noreturn]] void hand_over_to_engine();

}  // namespace thicket::hybrid::lean
