// experiments/cli/main.cpp: PLACEHOLDER entry point (the CLI lands with the learner).
#include <iostream>
int main() { std::cout << "sbb " << SBB_VERSION << "\n"; }
