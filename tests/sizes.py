"""Model sizes for tests: the A3D network at a fraction of the paper's widths, so that a test trains it
in seconds on one CPU core. Same layer structure as the paper's (four set-abstraction levels, four
feature-propagation layers, every encoder and head); only the channel counts and neighbourhood sizes
are smaller. Use as `A3DConfig.from_dict(SMALL_A3D)` (a plain dict, so it can be written into the
code string of a subprocess)."""
from __future__ import annotations

SMALL_A3D = dict(
    n_points=256, top_k=8, proposals=6, aff_points=8, aff_directions=8, aff_topk=3,
    sa=[dict(npoint=1024, radius=0.1, nsample=16, mlp=[16, 16, 32]),
        dict(npoint=256, radius=0.2, nsample=16, mlp=[32, 32, 64]),
        dict(npoint=64, radius=0.4, nsample=16, mlp=[64, 64, 128]),
        dict(npoint=16, radius=0.8, nsample=16, mlp=[128, 128, 128])],
    fp=[[128, 128], [128, 128], [128, 64], [64, 64, 64]],
    feature_dim=64, point_dim=16, direction_dim=16, displacement_dim=32, context_dim=64, hidden_dim=64,
    latent_dim=32, motion_field_dim=16,
)
