"""The UR5 arms: URDF location, pinocchio kinematics, IK along gripper paths, reachability."""

from garmentfw_sapien_cloth.robot.kinematics import (
    ArmKinematics,
    IKResult,
    ur5_package_dir,
    ur5_urdf_path,
)

__all__ = ["ArmKinematics", "IKResult", "ur5_package_dir", "ur5_urdf_path"]
