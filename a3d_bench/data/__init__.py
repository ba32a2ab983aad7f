"""The HDF5 interaction dataset: schema, crash-safe sharded generation, validation, PyTorch access."""
