"""Basilisk's side of tests/python/test_reaction_wheels_basilisk.py, run in Basilisk's own venv
(.venv-bsk, tests/requirements-basilisk.txt): a rigid hub with balanced reaction wheels in free
space, under piecewise-constant motor torques held over each step.

Reads the case as JSON on stdin: ``dt``, ``hub_mass``, ``hub_inertia`` (3x3), ``omega0_b``
(rad/s), ``wheels`` (each ``axis``, ``js``, ``speed0_rpm``, ``max_torque``, ``max_speed_rpm``)
and ``commands`` (one list of motor torques per step, N m). Writes JSON on stdout: the hub's
``omega_BN_B`` and ``sigma_BN`` and the wheel speeds (rad/s) after every step.
"""

import json
import sys

from Basilisk.architecture import messaging
from Basilisk.simulation import reactionWheelStateEffector, spacecraft
from Basilisk.utilities import SimulationBaseClass, macros, simIncludeRW


def main():
    case = json.load(sys.stdin)
    dt, commands, n = case["dt"], case["commands"], len(case["wheels"])
    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("process")
    process.addTask(sim.CreateNewTask("task", macros.sec2nano(dt)))
    sc = spacecraft.Spacecraft()
    sc.hub.mHub = case["hub_mass"]
    sc.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
    sc.hub.IHubPntBc_B = case["hub_inertia"]
    sc.hub.omega_BN_BInit = [[w] for w in case["omega0_b"]]
    factory = simIncludeRW.rwFactory()
    for w in case["wheels"]:
        factory.create(
            "custom",
            w["axis"],
            Omega=w["speed0_rpm"],
            Omega_max=w["max_speed_rpm"],
            Js=w["js"],
            u_max=w["max_torque"],
            rWB_B=[0.0, 0.0, 0.0],
            RWModel=messaging.BalancedWheels,
        )
    effector = reactionWheelStateEffector.ReactionWheelStateEffector()
    factory.addToSpacecraft("wheels", effector, sc)
    payload = messaging.ArrayMotorTorqueMsgPayload()
    padding = [0.0] * (messaging.MAX_EFF_CNT - n)
    payload.motorTorque = commands[0] + padding
    message = messaging.ArrayMotorTorqueMsg().write(payload)
    effector.rwMotorCmdInMsg.subscribeTo(message)
    sim.AddModelToTask("task", effector, 2)
    sim.AddModelToTask("task", sc, 1)
    state = sc.scStateOutMsg.recorder()
    speeds = effector.rwSpeedOutMsg.recorder()
    sim.AddModelToTask("task", state)
    sim.AddModelToTask("task", speeds)
    sim.InitializeSimulation()
    # The command written before a step is the one its integration reads.
    for k, command in enumerate(commands):
        payload.motorTorque = command + padding
        message.write(payload)
        sim.ConfigureStopTime(macros.sec2nano((k + 1) * dt))
        sim.ExecuteSimulation()
    # The recorders hold the initial state too: sample k + 1 is the state after step k.
    json.dump(
        {
            "omega_BN_B": [list(map(float, x)) for x in state.omega_BN_B[1:]],
            "sigma_BN": [list(map(float, x)) for x in state.sigma_BN[1:]],
            "wheel_speeds": [list(map(float, x[:n])) for x in speeds.wheelSpeeds[1:]],
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
