// The decoder tests' helpers live with the viewer, which uses them for its decode timings.
export * from '../../viewer/gltf-streams.js';
