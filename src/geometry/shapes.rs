//! Procedural meshes written into caller-provided buffers.
