// The morphpack command line: pack, unpack, info, eval, sample.
//
// Exit codes: 0 success, 1 the command failed (the message names file, mesh and field),
// 2 a usage error (unknown command or option, missing argument).
#pragma once

namespace mpgltf {

int RunCli(int argc, char** argv);

}  // namespace mpgltf
