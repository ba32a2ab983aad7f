"""The A3D networks: PointNet++ backbone (pointnet2), inputs from observations or dataset rows
(inputs), the typed model config (config) and the scoring / proposal / affordance networks
with the decision rule (networks)."""
