"""The juggler robot: kinematics, workspace, juggling dynamics and hardware."""
