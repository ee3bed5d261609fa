// Types of morphpack/gltf-transform/config.mjs: a configuration of the gltf-transform CLI.
import type { Extension } from '@gltf-transform/core';
declare const config: {
  extensions: (typeof Extension)[];
  dependencies: Record<string, unknown>;
  onProgramReady: (params: { program: unknown; io: unknown; Session: unknown }) => void;
};
export default config;
