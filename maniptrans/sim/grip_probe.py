"""A grip probe: how fast a box squeezed between two plates slides down under a physics setting.

MuJoCo's contacts are soft: with pyramidal friction cones and ``impratio`` 1 (MuJoCo's defaults) a grasped object
creeps out of a grip at a speed that more squeeze does not reduce (MuJoCo's modelling guide, "contact slippage").
``benchmarks/contact_creep.py`` prints the speed per setting; the tests hold the default to a firm grip.
"""

from __future__ import annotations

import mujoco

from maniptrans.config import SimConfig
from maniptrans.sim.scene import set_contact_softness, set_options


def squeeze_model(sim: SimConfig) -> mujoco.MjModel:
    """A 30 x 20 x 20 cm box of 1 kg between two 0.5 kg plates on horizontal slides (one motor each, ``ctrl`` in N
    pushing inward), with ``sim``'s options, hand friction on the plates and object friction on the box."""
    spec = mujoco.MjSpec()
    set_options(spec, sim)
    hand_friction = [sim.friction.hand, sim.friction.hand_torsional, 0.0001]
    for name, x, gear in (("left", -0.16, 1.0), ("right", 0.16, -1.0)):
        body = spec.worldbody.add_body(name=name, pos=[x, 0, 0.5])
        body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0], damping=5.0)
        plate = body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.05, 0.05], mass=0.5, friction=hand_friction, condim=sim.condim
        )
        set_contact_softness(plate, sim)
        spec.add_actuator(target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT, gear=[gear, 0, 0, 0, 0, 0])
    box = spec.worldbody.add_body(name="box", pos=[0, 0, 0.5])
    box.add_freejoint()
    geom = box.add_geom(
        type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.15, 0.1, 0.1], mass=1.0, friction=[sim.friction.object, 0.005, 0.0001]
    )
    set_contact_softness(geom, sim)
    return spec.compile()


def slide_speed(sim: SimConfig, force: float) -> float:
    """The squeezed box's downward speed (cm/s) over 2 s, after 1 s of settling, with each plate pushed inward with
    ``force`` N (:func:`squeeze_model`)."""
    model = squeeze_model(sim)
    data = mujoco.MjData(model)
    data.ctrl[:] = force
    steps = round(1.0 / model.opt.timestep)
    mujoco.mj_step(model, data, nstep=steps)
    z0 = float(data.body("box").xpos[2])
    mujoco.mj_step(model, data, nstep=2 * steps)
    return 100 * (z0 - float(data.body("box").xpos[2])) / 2.0
