"""The sums of the certificates' mean-value forms, in one order.

A mean-value form adds terms: f(m) + sum_j df/dz_j (X) (X_j - m_j), and under a tolerance the lengths'
terms.  In balls the order hardly matters; in intervals on floats each addition rounds outward, so
the order is part of the bounds.  Every arithmetic here adds from the left, starting at the first
term (no 0 + ..., which would widen an interval by an ulp for nothing), and the compiled mirror of the
tests (rprsym.distance.compiled_subboxes) adds in the same order: so its bounds are these, as equal floats.

Examples
--------
>>> from rprsym.distance.forms import total
>>> total([1.0, 2.0, 3.0]), total([])
(6.0, 0)
"""


def total(terms):
    """terms[0] + terms[1] + ... from the left (0 for none): the one order in which every arithmetic
    here, and its compiled mirror (rprsym.distance.compiled_subboxes), adds."""
    out = terms[0] if terms else 0
    for term in terms[1:]:
        out = out + term
    return out


def along_lengths(dg, lengths):
    """The lengths' term of a mean-value form: sum_l (df/dg . dg/dl) (l - drawing_l), from dg (n, 6),
    df/dg in the kernels' geometry over the sub-boxes and every built robot; `lengths` the terms
    [(dg/dl column, l - drawing)] in the same arithmetic."""
    return total([total([dg[:, j] * column[j] for j in range(6)]) * offset for column, offset in lengths])
