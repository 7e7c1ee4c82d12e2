//! Parameter sweeps: deterministic shards, resume, merge (issue 5; placeholder).
