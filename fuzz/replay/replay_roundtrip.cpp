// fuzz_roundtrip's entry point under a name of its own, for fuzz_replay (see replay_main.cpp).
#define LLVMFuzzerTestOneInput FuzzRoundtripEntry
#include "../fuzz_roundtrip.cpp"
