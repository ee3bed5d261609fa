// fuzz_connectivity's entry point under a name of its own, for fuzz_replay (see replay_main.cpp).
#define LLVMFuzzerTestOneInput FuzzConnectivityEntry
#include "../fuzz_connectivity.cpp"
