"""RowCache: per-row tuples of tensors, packed, filled as rows are used; ResetOutputs: reset outputs at any gravity."""

import torch

from maniptrans.envs.reset_cache import ResetOutputs, RowCache


def values(rows: torch.Tensor) -> tuple:
    r = rows.float()
    return (r[:, None, None] * torch.ones(1, 2, 3), None, r[:, None] + torch.arange(4.0))


def test_a_lookup_hits_only_when_every_row_was_stored_and_gives_back_their_values():
    cache = RowCache(10, max_values=1000)
    assert cache.get(torch.tensor([1])) is None  # nothing stored yet
    cache.put(torch.tensor([1, 4, 4]), values(torch.tensor([1, 4, 4])))  # a row twice: the same values
    assert cache.get(torch.tensor([1, 5])) is None
    rows = torch.tensor([4, 1, 4])
    got = cache.get(rows)
    want = values(rows)
    assert got[1] is None
    for g, w in zip(got, want, strict=True):
        if w is not None:
            assert g.shape == w.shape and torch.equal(g, w)
    cache.clear()
    assert cache.get(torch.tensor([1])) is None


def test_a_cache_too_large_for_its_limit_or_of_mixed_dtypes_stays_off():
    big = RowCache(10, max_values=50)  # 10 rows of 10 values
    big.put(torch.tensor([0]), values(torch.tensor([0])))
    assert not big.enabled and big.get(torch.tensor([0])) is None
    mixed = RowCache(10, max_values=1000)
    mixed.put(torch.tensor([0]), (torch.zeros(1, 2), torch.zeros(1, 2, dtype=torch.long)))
    assert not mixed.enabled and mixed.get(torch.tensor([0])) is None


def weight_terms(rows: torch.Tensor, gravity: torch.Tensor, calls: list | None = None):
    """Reset terms like the env's: a group with a mass times gravity column, one without gravity, errors."""
    if calls is not None:
        calls.append(gravity.clone())
    r = rows.float()[:, None]
    mass = 0.1 + 0.37 * r  # (K, 1) kg
    group = torch.cat([r - 0.3, -r, mass * gravity[:, None]], -1)  # the last column: a weight (N)
    return (group, torch.sin(r) * torch.ones(1, 3)), r * 0.01


def test_reset_outputs_hold_at_any_gravity_bit_for_bit_when_gravity_only_scales_a_quantity():
    cache = ResetOutputs(10, max_values=1000)
    rows = torch.tensor([3, 7, 3])
    calls = []
    got = cache.fill(rows, torch.full((3,), 2.4525), lambda g: weight_terms(rows, g, calls))
    assert len(calls) == 3 and cache.affine  # at the envs' gravity, then at 0 and 1 m/s^2
    for g, w in zip(got[0], weight_terms(rows, torch.full((3,), 2.4525))[0], strict=True):
        assert torch.equal(g, w)
    for value in (0.0, 1.0, 4.905, 9.81, 7.3575 + 1e-3):
        gravity = torch.tensor([value, 9.81, value])
        (groups, errors) = cache.get(rows, gravity)
        want_groups, want_errors = weight_terms(rows, gravity)
        assert torch.equal(errors, want_errors)
        for g, w in zip(groups, want_groups, strict=True):
            assert torch.equal(g, w), value
    cache.gravity_changed()  # nothing to forget
    assert cache.get(rows, torch.zeros(3)) is not None


def test_reset_outputs_that_depend_on_gravity_otherwise_are_kept_per_gravity_and_forgotten_when_it_moves():
    def squared(rows, g):
        (group, other), errors = weight_terms(rows, g)
        return (group * g[:, None], other), errors  # g^2: not affine

    cache = ResetOutputs(10, max_values=1000)
    rows = torch.tensor([1, 2])
    gravity = torch.full((2,), 3.0)
    cache.fill(rows, gravity, lambda g: squared(rows, g))
    assert not cache.affine
    groups, _ = cache.get(rows, gravity)
    assert torch.equal(groups[0], squared(rows, gravity)[0][0])
    cache.gravity_changed()
    assert cache.get(rows, gravity) is None


def test_reset_outputs_whose_affine_form_would_not_fit_are_kept_per_gravity():
    rows = torch.tensor([0, 1])
    terms = weight_terms(rows, torch.ones(2))
    width = sum(g.shape[1] for g in terms[0]) + terms[1].shape[1]  # 7 values per row at one gravity
    cache = ResetOutputs(10, max_values=10 * width)
    calls = []
    cache.fill(rows, torch.ones(2), lambda g: weight_terms(rows, g, calls))
    assert not cache.affine and cache.enabled and len(calls) == 1
    assert cache.get(rows, torch.ones(2)) is not None


def test_reset_outputs_of_a_task_without_observation_groups_keep_the_errors():
    rows = torch.tensor([2, 4])
    cache = ResetOutputs(10, max_values=1000)
    cache.fill(rows, torch.ones(2), lambda g: ((), rows.float()[:, None] * g[:, None] * 0 + 1.5))
    groups, errors = cache.get(rows, torch.full((2,), 3.0))
    assert groups == () and torch.equal(errors, torch.full((2, 1), 1.5))
