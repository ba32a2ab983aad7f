"""Visualisation: Rerun recordings of episodes (point clouds, affordance, supports, displacement)."""
