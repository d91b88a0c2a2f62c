"""
Load your robot
===============

You have a robot described as a URDF file, a DH table (standard or modified) or an
MJCF file, and you want a :class:`robodyn.Model` whose kinematics and dynamics you
can trust. It follows lecture 001 (seeds/001_e7e25e19ec95f092.txt), section
"Inverse dynamic model dependencies": the model
Γ − Jᵀ h = B q̈ + C q̇ + F_v q̇ + F_s sgn(q̇) + G needs the geometry, the inertial
parameters and the actuators (gear ratio, rotor inertia, friction). This page shows
where each comes from, and what robodyn says when a description is wrong.

The three descriptions of one planar two-link arm (URDF, standard DH, modified DH)
are built below and shown to give the same tool pose and the same torques.
"""

import os
import tempfile

import numpy as np

import robodyn as rd

# %%
# A URDF file
# -----------
#
# :func:`robodyn.load_urdf` reads any URDF (a path or the XML text itself): fixed
# joints are merged into their parent body and every link stays available as a
# frame. ``<dynamics damping friction>`` is joint-side viscous and Coulomb friction.
# Here a two-link arm moving in the horizontal plane (joints about z, URDF's default
# gravity along −z, so no gravity torque about the joint axes).

URDF = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <link name="fore">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="3"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.4 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="4"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="fore"/><child link="tool"/>
    <origin xyz="0.3 0 0"/>
  </joint>
</robot>
"""

workdir = tempfile.mkdtemp()
urdf_path = os.path.join(workdir, "two_link.urdf")
with open(urdf_path, "w") as f:
    f.write(URDF)

arm = rd.load_urdf(urdf_path)
print(arm, arm.joint_names, arm.frame_names)
print("friction (joint side): F_v", arm.viscous, "F_s", arm.coulomb_pos)

# %%
# The built-in robots include the Franka Panda and the UR5 (their URDF files as
# published, with sources); ``robodyn.models.names()`` lists all of them.

print(rd.models.names())
panda = rd.models.load("panda")
ur5 = rd.models.load("ur5")
print(panda, ur5)

# %%
# A DH table, standard and modified
# ---------------------------------
#
# :func:`robodyn.from_dh` takes rows of :class:`robodyn.DHLink`. In the **standard**
# convention a row's inertial parameters are in DH link frame i, at the *end* of
# the link, so the upper arm's CoM is at x = −0.2 m; in the **modified** convention
# (Craig, Khalil-Kleinfinger) frame i sits at joint i, the CoM at +0.2 m, and the
# link length moves to the next row (a(i−1)). docs/conventions.md, "DH tables",
# gives both transforms.

I_upper = np.diag([0.001, 0.03, 0.03])
I_fore = np.diag([0.0005, 0.008, 0.008])
standard = rd.from_dh(
    [
        rd.DHLink(a=0.4, mass=2.0, com=(-0.2, 0, 0), inertia=I_upper),
        rd.DHLink(a=0.3, mass=1.0, com=(-0.15, 0, 0), inertia=I_fore),
    ],
    "standard",
    name="two_link_dh",
)
tool = np.eye(4)
tool[0, 3] = 0.3  # the tool 0.3 m along x of the last modified-DH frame
modified = rd.from_dh(
    [
        rd.DHLink(a=0.0, mass=2.0, com=(0.2, 0, 0), inertia=I_upper),
        rd.DHLink(a=0.4, mass=1.0, com=(0.15, 0, 0), inertia=I_fore),
    ],
    "modified",
    name="two_link_mdh",
    tool=tool,
)

# %%
# The three descriptions are one arm: the same tool pose and, without the URDF's
# friction (``actuators=False``), the same inverse dynamic model on random states.

rng = np.random.default_rng(0)
q, qd, qdd = rng.uniform(-2, 2, (3, 50, 2))
poses = [rd.frame_pose(m, q, "tool") for m in (arm, standard, modified)]
taus = [rd.inverse_dynamics(m, q, qd, qdd, actuators=False) for m in (arm, standard, modified)]
for name, pose, tau in zip(("standard DH", "modified DH"), poses[1:], taus[1:], strict=True):
    pose_gap = np.abs(pose - poses[0]).max()
    tau_gap = np.abs(tau - taus[0]).max()
    print(f"URDF vs {name}: pose {pose_gap:.1e} m, torque {tau_gap:.1e} N m")
    assert pose_gap < 1e-12 and tau_gap < 1e-10 * np.abs(taus[0]).max()

# %%
# The closed form of the planar arm's elbow-straight tool position, x = l1 + l2 at
# q = 0, checks the geometry itself:

x_tool = rd.frame_pose(arm, np.zeros(2), "tool")[0, 3]
assert abs(x_tool - (0.4 + 0.3)) < 1e-15
print("tool at q = 0:", x_tool, "m")

# %%
# A DH table can also live in a JSON file (:func:`robodyn.load_dh`; no code is
# evaluated), and the command line reads all three formats:
# ``robodyn info two_link.urdf``, ``robodyn info my_arm.json``.
#
# MJCF
# ----
#
# :func:`robodyn.load_mjcf` reads MuJoCo's XML through MuJoCo's own compiler, so it
# needs the ``mjcf`` extra (``pip install robodyn[mjcf]``); every MJCF convention
# (default classes, ``inertiafromgeom``, degrees) then means exactly what MuJoCo makes
# of it, and ``<equality><connect>`` / ``<weld>`` become loop closures (a
# :class:`robodyn.ClosedChain`). ``armature`` becomes the rotor inertia with the
# gear of the joint's actuator, so ``model.armature`` equals MuJoCo's
# ``dof_armature``. docs/mjcf.md lists what is read and what is not; this page does
# not run it so that it builds without MuJoCo.
#
# Inspect the model
# -----------------
#
# ``robodyn info FILE`` prints the joints, inertial and motor parameters, frames and
# the tool pose; from Python the same text is :func:`robodyn.describe` (at ``q``,
# default zeros).

print(rd.describe(rd.load_urdf(urdf_path)))

# %%
# Add a payload
# -------------
#
# :func:`robodyn.with_payload` returns a new model with a load fixed at a frame (a
# point mass or a rigid body), combined with that frame's body, so every algorithm
# sees it. With gravity along −y the arm is now vertical; a 2 kg point load at the
# tool adds m g (l1 + l2) to the shoulder's gravity torque and m g l2 to the
# elbow's at q = 0 (the arm horizontal, its tool at x = 0.7 m).

vertical = arm.replace(gravity=np.array([0.0, -9.81, 0.0]))
loaded = rd.with_payload(vertical, 2.0, frame="tool")
extra = rd.gravity_torque(loaded, np.zeros(2)) - rd.gravity_torque(vertical, np.zeros(2))
closed_form = 2.0 * 9.81 * np.array([0.4 + 0.3, 0.3])
print("gravity torque of the load:", extra, "N m; closed form", closed_form)
assert np.allclose(extra, closed_form, rtol=1e-12, atol=1e-12)

# %%
# Actuators: gear ratio, rotor inertia, friction
# ----------------------------------------------
#
# An :class:`robodyn.Actuator` per joint holds the gear ratio N (motor turns per
# joint turn), the rotor inertia I_m (motor side; the joint sees the armature
# N² I_m), joint-side viscous F_v and Coulomb F_s± friction and an optional spring.
# A datasheet gives friction on the motor side: ``Actuator.from_motor_side``
# converts it (F_v = N² B_m, F_s = \|N\| T_c).

drives = (
    rd.Actuator(gear_ratio=100.0, rotor_inertia=2e-5, viscous=0.5, coulomb_pos=1.0),
    rd.Actuator.from_motor_side(50.0, rotor_inertia=1e-5, viscous=1e-4, coulomb_pos=0.02),
)
driven = arm.replace(actuators=drives)
print("armature N² I_m:", driven.armature, "kg m²; F_v:", driven.viscous)
assert np.allclose(driven.armature, [100.0**2 * 2e-5, 50.0**2 * 1e-5], rtol=1e-12)
assert np.allclose(driven.viscous, [0.5, 50.0**2 * 1e-4], rtol=1e-12)

# %%
# The actuator part of the lectures' model, N² I_m q̈ + F_v q̇ + F_s sgn(q̇), is the
# difference between the torques with and without actuators — checked here on the
# batch above against that closed form:

with_drives = rd.inverse_dynamics(driven, q, qd, qdd)
rigid = rd.inverse_dynamics(driven, q, qd, qdd, actuators=False)
actuator_part = (
    driven.armature * qdd + driven.viscous * qd + driven.coulomb_pos * np.sign(qd)
)  # F_s+ = F_s− here, so one sign term covers both directions
gap = np.abs(with_drives - rigid - actuator_part).max()
print(f"actuator part vs closed form: {gap:.1e} N m")
assert gap < 1e-10 * np.abs(with_drives).max()
print("motor torques Γ/N at the first sample:", rd.motor_torques(driven, with_drives[0]))

# %%
# What a bad description looks like
# ----------------------------------
#
# A description robodyn cannot accept raises :class:`robodyn.ModelError` naming the
# file, the element (line) and the joint or field; a bad argument raises
# ``ValueError`` naming the argument.

broken = URDF.replace('<child link="fore"/>', '<child link="forearm"/>')
bad_path = os.path.join(workdir, "broken.urdf")
with open(bad_path, "w") as f:
    f.write(broken)
for attempt in (
    lambda: rd.load_urdf(bad_path),
    lambda: rd.load_urdf(URDF.replace('value="2.0"', 'value="-2.0"')),
    lambda: rd.from_dh([rd.DHLink(a=0.4, theta=0.3)], "standard"),
    lambda: arm.replace(actuators=(rd.Actuator(gear_ratio=0.0), rd.Actuator())),
):
    try:
        attempt()
    except rd.ModelError as error:
        print("ModelError:", error)
    else:
        raise AssertionError("a bad description was accepted")
try:
    rd.inverse_dynamics(arm, q[0], qd[0], np.zeros(3))
except ValueError as error:
    print("ValueError:", error)
