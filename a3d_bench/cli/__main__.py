"""`python -m a3d_bench.cli ...`: the same command line as `a3d-bench ...`."""
from . import main

main()
