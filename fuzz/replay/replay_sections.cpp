// fuzz_sections's entry point under a name of its own, for fuzz_replay (see replay_main.cpp).
#define LLVMFuzzerTestOneInput FuzzSectionsEntry
#include "../fuzz_sections.cpp"
