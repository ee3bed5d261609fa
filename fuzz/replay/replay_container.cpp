// fuzz_container's entry point under a name of its own, for fuzz_replay (see replay_main.cpp).
#define LLVMFuzzerTestOneInput FuzzContainerEntry
#include "../fuzz_container.cpp"
