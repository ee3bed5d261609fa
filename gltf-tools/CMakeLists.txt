# The morphpack command line: glTF in and out (issue 3). Uses only the library's public API.
