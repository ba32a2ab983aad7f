"""The HDF5 interaction dataset: schema, sample rows and chunks, the versioned store with its
validation, PyTorch access. Generating it is a workflow (a3d_bench/workflows/generate.py)."""
