"""RowCache: per-row tuples of tensors, packed, filled as rows are used."""

import torch

from maniptrans.envs.reset_cache import RowCache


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
