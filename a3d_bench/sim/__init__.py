"""ManiSkill3 / SAPIEN side: building catalog parts into scenes, the work table, the support gripper."""
