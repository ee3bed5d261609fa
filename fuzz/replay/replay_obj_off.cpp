// fuzz_obj_off's entry point under a name of its own, for fuzz_replay (see replay_main.cpp).
#define LLVMFuzzerTestOneInput FuzzObjOffEntry
#include "../fuzz_obj_off.cpp"
