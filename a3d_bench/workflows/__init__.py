"""Workflows that drive the layers below them: generating the interaction dataset (generate: the
protocol's episodes run by data-collection methods, stored as HDF5 chunks) and A3D's online
adaptation (adapt: fine-tuning a checkpoint on episodes it runs itself)."""
