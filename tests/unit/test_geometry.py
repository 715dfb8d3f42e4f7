import math

import torch

from maniptrans.geometry import (
    axis_angle_matrix,
    axis_rotations_matrix,
    matrix_to_quat,
    quat_mul,
    quat_to_matrix,
)


def random_quats(n, seed=0):
    g = torch.Generator().manual_seed(seed)
    q = torch.randn(n, 4, generator=g, dtype=torch.float64)
    return q / q.norm(dim=-1, keepdim=True)


def test_quat_matrix_round_trip():
    q = random_quats(500)
    q = torch.where(q[:, :1] < 0, -q, q)
    assert torch.allclose(matrix_to_quat(quat_to_matrix(q)), q, atol=1e-10)


def test_quat_mul_matches_matrix_product():
    a, b = random_quats(100, 1), random_quats(100, 2)
    assert torch.allclose(quat_to_matrix(quat_mul(a, b)), quat_to_matrix(a) @ quat_to_matrix(b), atol=1e-10)


def test_axis_angle_rotates_x_to_y_about_z():
    R = axis_angle_matrix(torch.tensor([0.0, 0.0, 1.0], dtype=torch.float64), torch.tensor(math.pi / 2))
    assert torch.allclose(
        R @ torch.tensor([1.0, 0, 0], dtype=torch.float64), torch.tensor([0.0, 1, 0]).double(), atol=1e-12
    )


def test_axis_rotations_compose_in_order():
    R = axis_rotations_matrix([("z", 90), ("x", 90)])
    Rz = axis_rotations_matrix([("z", 90)])
    Rx = axis_rotations_matrix([("x", 90)])
    assert torch.allclose(R, Rz @ Rx)
    assert not torch.allclose(R, Rx @ Rz)
