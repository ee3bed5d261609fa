// morphpack: the command-line converter for EXT_morph_pca_compression (cli.hpp).
#include "cli.hpp"

int main(int argc, char** argv) { return mpgltf::RunCli(argc, argv); }
