"""``adapark.bench.suites``: which episodes run."""

from adapark.bench import suites


def test_random_sizes_are_seeded_rounded_and_in_range():
    (l_lo, l_hi), (w_lo, w_hi) = suites.HELD_OUT_SIZES
    sizes = suites.random_sizes(50, suites.HELD_OUT_SIZES, seed=3)
    assert sizes == suites.random_sizes(50, suites.HELD_OUT_SIZES, seed=3)
    assert sizes != suites.random_sizes(50, suites.HELD_OUT_SIZES, seed=4)
    for length, width in sizes:
        assert l_lo <= length <= l_hi and w_lo <= width <= w_hi
        assert round(length, 3) == length and round(width, 3) == width


def test_size_classes_and_row_order():
    assert [suites.size_class(x) for x in (3.9, 4.2, 5.0, 5.4, 120.0)] == [
        "L < 4.2 m",
        "L 4.2-4.8 m",
        "L 4.8-5.4 m",
        "L >= 5.4 m",
        "L >= 5.4 m",
    ]
    labels = ["all", "L >= 5.4 m", "van", "L < 4.2 m", "city"]
    assert sorted(labels, key=suites.vehicle_order) == [
        "city",
        "van",
        "L < 4.2 m",
        "L >= 5.4 m",
        "all",
    ]
