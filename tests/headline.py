"""The README's headline numbers as ID'd records, with the digits the README prints.

Each record: id -> (the text README.md prints, tolerance, where results.json holds it).  A tolerance is the
README's rounding (half a unit of its last digit) plus the accuracy of the computation: 1e-6
for certified exact distances (rprsym.distance.exact.CERTIFY_GAP x L = 1.04e-6), nothing more for deterministic
lattice searches (their centers are multiples of a power of 2 around Q0).  tests/test_headline.py
recomputes the cheap ones (and checks that the README prints every record as it is written here);
tests/test_report.py checks all of them against the results.json of a full `rprsym reproduce`.
"""



def rounding(decimals):
    """Half a unit of the last printed decimal (a hair more: a value printed by rounding a tie)."""
    return 0.5 * 10.0**-decimals * (1 + 1e-9)


SIX, FOUR, THREE = rounding(6), rounding(4), rounding(3)
EXACT = 20.84 * 5e-8 + SIX  # certified to CERTIFY_GAP x L, printed to 6 decimals

TEXT = {
    # the paper's sampled distance at Q0 (Eq. (7) on a surface sampled every 1 unit)
    "ex1.sampled_at_q0": ("5.561930", SIX, ("examples", "ex1", "sampled_at_q0", "distance")),
    "ex2.sampled_at_q0": ("4.000000", SIX, ("examples", "ex2", "sampled_at_q0", "distance")),
    # exact, certified distances
    "ex1.exact_at_q0": ("5.234018", EXACT, ("examples", "ex1", "exact_at_q0", "distance")),
    "ex2.exact_at_q0": ("3.890692", EXACT, ("examples", "ex2", "exact_at_q0", "distance")),
    "ex1.exact_at_paper_center": ("7.007157", EXACT, ("examples", "ex1", "exact_at_published_center", "distance")),
    "ex2.exact_at_paper_center": ("5.627086", EXACT, ("examples", "ex2", "exact_at_published_center", "distance")),
    # the singular points found inside the paper's cubes (each re-verified independently)
    "ex1.paper_cube_witness": ("(34.609, 31.885, 37.131)", THREE, ("examples", "ex1", "published_cube", "witness")),
    "ex2.paper_cube_witness": ("(43.804, 44.348, 38.497)", THREE, ("examples", "ex2", "published_cube", "witness")),
    # the paper's procedure: Hooke-Jeeves on the sampled distance, and the exact distance there
    "ex1.hooke_jeeves_sampled.center": ("(41.5, 24.75, 44.0)", FOUR, ("examples", "ex1", "hooke_jeeves_sampled", "center")),
    "ex2.hooke_jeeves_sampled.center": ("(31.0, 45.125, 30.75)", FOUR, ("examples", "ex2", "hooke_jeeves_sampled", "center")),
    "ex1.hooke_jeeves_sampled.exact": ("7.006354", EXACT, ("examples", "ex1", "hooke_jeeves_sampled", "exact", "distance")),
    "ex2.hooke_jeeves_sampled.exact": ("5.313426", EXACT, ("examples", "ex2", "hooke_jeeves_sampled", "exact", "distance")),
    # Hooke-Jeeves on the exact distance
    "ex1.hooke_jeeves_exact.center": ("(41.8457, 25.0000, 44.3438)", FOUR, ("examples", "ex1", "hooke_jeeves_exact", "center")),
    "ex2.hooke_jeeves_exact.center": ("(34.0371, 47.5000, 32.4375)", FOUR, ("examples", "ex2", "hooke_jeeves_exact", "center")),
    "ex1.hooke_jeeves_exact.distance": ("7.055144", EXACT, ("examples", "ex1", "hooke_jeeves_exact", "distance", "distance")),
    "ex2.hooke_jeeves_exact.distance": ("5.540845", EXACT, ("examples", "ex2", "hooke_jeeves_exact", "distance", "distance")),
    # the max-min ascent from Q0
    "ex1.ascent.center": ("(41.6655, 24.8045, 44.1449)", FOUR, ("examples", "ex1", "ascent", "center")),
    "ex2.ascent.center": ("(40.0000, 53.5284, 37.6952)", FOUR, ("examples", "ex2", "ascent", "center")),
    "ex1.ascent.distance": ("7.056945", EXACT, ("examples", "ex1", "ascent", "distance", "distance")),
    "ex2.ascent.distance": ("5.748504", EXACT, ("examples", "ex2", "ascent", "distance", "distance")),
    # the certified largest cube centered in Q0 +- 10: its proved upper bound and gap (the search's
    # boxes depend on pruning decisions, so the bound's last digits may move by rounding: 1e-6)
    "ex1.global.upper_bound": ("7.058981", 1e-6 + SIX, ("examples", "ex1", "global", "optimality", "upper_bound")),
    "ex2.global.upper_bound": ("5.750574", 1e-6 + SIX, ("examples", "ex2", "global", "optimality", "upper_bound")),
    "ex1.global.gap": ("0.002037", 1e-6 + SIX, ("examples", "ex1", "global", "optimality", "gap")),
    "ex2.global.gap": ("0.002071", 1e-6 + SIX, ("examples", "ex2", "global", "optimality", "gap")),
    "ex1.largest.half_width": ("6.956945", EXACT, ("examples", "ex1", "global", "half_width")),
    "ex2.largest.half_width": ("5.648504", EXACT, ("examples", "ex2", "global", "half_width")),
    # the maximal boxes from the best cubes (half-widths after the margin)
    "ex1.box.half_widths": ("(8.049, 5.980, 7.516)", THREE, ("boxes", "ex1", "half_widths")),
    "ex2.box.half_widths": ("(7.561, 3.907, 7.034)", THREE, ("boxes", "ex2", "half_widths")),
    # the largest cube over the default joint range
    "optimum.center": ("(41.6655, 24.8045, 44.1449)", FOUR, ("optimum", "center")),
    "optimum.distance": ("7.056945", EXACT, ("optimum", "distance", "distance")),
    "optimum.upper_bound": ("7.058847", 1e-6 + SIX, ("optimum", "optimality", "upper_bound")),
}


def parsed(text):
    """A record's printed text as a number or a tuple of numbers."""
    return tuple(float(x) for x in text.strip("()").split(", ")) if text.startswith("(") else float(text)


# id -> (value, tolerance, path); PRINTED: id -> the text README.md prints
RECORDS = {name: (parsed(text), tolerance, path) for name, (text, tolerance, path) in TEXT.items()}
PRINTED = {name: text for name, (text, _, _) in TEXT.items()}


def lookup(results, path):
    for key in path:
        results = results[key]
    return results
