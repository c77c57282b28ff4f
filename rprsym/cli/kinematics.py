"""`rprsym ik` and `rprsym dk`: a pose's leg lengths, and a joint vector's assembly modes."""

import math

from ..core.markup import plural
from ..kinematics.direct import direct_kinematics
from ..kinematics.inverse import aspect, det_a, leg_lengths
from .tables import emit, in_unit, robot_of, table


def cmd_ik(args):
    robot = robot_of(args)
    pose = [args.x, args.y, args.alpha]
    rho = leg_lengths(robot, pose)
    det = float(det_a(robot, pose))
    sign = int(aspect(robot, pose))
    payload = {"pose": pose, "rho": rho.tolist(), "det_a": det, "aspect": sign, "geometry": robot.manipulator.name}
    emit(args, payload, table([in_unit(robot, "rho1"), in_unit(robot, "rho2"), in_unit(robot, "rho3"), in_unit(robot, "det A", 4), "aspect"],
                              [(*map(float, rho), det, f"{sign:+d}")]))
    return 0


def cmd_dk(args):
    robot = robot_of(args)
    rho = [args.rho1, args.rho2, args.rho3]
    modes = direct_kinematics(robot, rho)
    solutions = [{"mode": i + 1, "x": s.x, "y": s.y, "alpha": s.alpha, "aspect": s.det_sign} for i, s in enumerate(modes)]
    payload = {"rho": rho, "solutions": solutions, "geometry": robot.manipulator.name}
    rows = [(i + 1, s.x, s.y, s.alpha, math.degrees(s.alpha), f"{s.det_sign:+d}") for i, s in enumerate(modes)]
    text = f"{plural(len(modes), 'assembly mode')} at rho = {rho}\n" + table(["#", in_unit(robot, "x"), in_unit(robot, "y"), "alpha [rad]",
                                                                                 "alpha [deg]", "aspect"], rows)
    emit(args, payload, text)
    return 0
