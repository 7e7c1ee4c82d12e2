//! SVG pictures of disk configurations (snapshots), drawn to scale.
