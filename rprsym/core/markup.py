"""The text markup of the report and of the command line's tables: one source, three outputs.

Text is written in a small subset of LaTeX: inline math `$...$`, `\\emph{}`, `\\textbf{}`,
`\\texttt{}`, `\\href{relative path}{text}` (a link to a file of the report), `~`, `--`, `\\%`, `\\&`, `\\_`, and (in the derivation fragments) `equation`
environments.  `to_latex` makes it safe for pdflatex (long formulas breakable); `to_html`
turns it into HTML with the math as MathML (latex2mathml, of the report extra), so the HTML
report needs no script and no font from anywhere; `to_text` gives plain text for a terminal
or a window title.
"""

import html
import re

from .errors import MissingExtraError

MATH = re.compile(r"(?<!\\)\$([^$]*[^$\\])\$")  # an escaped \$ is a dollar sign, not math
EQUATION = re.compile(r"\\begin\{equation\}(?:\\label\{[^}]*\})?(?:\\tag\{([^}]*)\})?\s*(.*?)\s*\\end\{equation\}", re.S)
COMMANDS = {"emph": "em", "textbf": "strong", "texttt": "code"}
HREF = re.compile(r"\\href\{([^{}]*)\}\{([^{}]*)\}")
LONG_FORMULA = 160  # characters of LaTeX beyond which a display formula is set as breakable text math
TEX_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_", "{": r"\{", "}": r"\}",
               "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}
TEX_SPECIAL_CHAR = {tex: char for char, tex in TEX_SPECIAL.items()}


def scientific(x, digits=1):
    """A number as math markup: 1.5 \\times 10^{-15} (no $: for use inside a formula); 0 as 0."""
    if x == 0:
        return "0"
    mantissa, exponent = f"{x:.{digits}e}".split("e")
    return f"{mantissa} \\times 10^{{{int(exponent)}}}"


def number(x, math=False):
    """A number as markup, as :g prints it, but 1e-05 as 1 \\times 10^{-5} (never 'e - 5' in TeX):
    in $...$ unless `math` (for use inside a formula)."""
    text = f"{x:g}"
    if "e" not in text:
        return text
    mantissa, exponent = text.split("e")
    body = f"{mantissa} \\times 10^{{{int(exponent)}}}"
    return body if math else f"${body}$"


def plural(n, word, words=None):
    """'1 cusp', '6 cusps', '2 branches' (words: the plural when not word + 's')."""
    return f"{n} {word if n == 1 else words or word + 's'}"


def listed(items):
    """'1', '1 and 2', '1, 2 and 3'."""
    items = [str(i) for i in items]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def vector(v, digits=4):
    """A vector as text: (1.2346, 2.0000)."""
    return "(" + ", ".join(f"{x:.{digits}f}" for x in v) + ")"


def printed(v):
    """A value of the paper with the digits the paper prints: 7.175, (41.625, 24.875, 44.125)."""
    return "(" + ", ".join(f"{x:g}" for x in v) + ")" if isinstance(v, (list, tuple)) else f"{v:g}"


# pdflatex with T1 + utf8 sets Latin-1 and these; any other character stops the compile.
TEX_TYPESET = frozenset(map(chr, range(0x20, 0x7F))) | frozenset(map(chr, range(0xA0, 0x100))) | frozenset("\u2013\u2014\u2018\u2019\u201c\u201d")


def escape_tex(text):
    """Plain text (a robot's name, a version string) made literal for the markup (and so for LaTeX)."""
    return "".join(TEX_SPECIAL.get(ch, ch) for ch in str(text))


def _typesettable(text):
    """A character pdflatex cannot set is printed as its code point, [U+03A9], rather than failing the build."""
    return "".join(ch if ch in TEX_TYPESET or ch in "\n\t" else f"[U+{ord(ch):04X}]" for ch in text)


def _breakable(formula):
    """TeX breaks inline math at binary operators, but not inside \\left( ... \\right) groups."""
    return formula.replace(r"\left(", "(").replace(r"\right)", ")")


def to_latex(text):
    """Report markup -> LaTeX: long display equations become breakable paragraphs."""
    def display(match):
        tag, body = match.group(1), match.group(2)
        if len(body) <= LONG_FORMULA:
            return match.group(0)
        number = f"\\nobreak\\hfill\\nobreak({tag})" if tag else ""  # a broken formula keeps its number
        return "\\begin{flushleft}\\hspace*{2em}$\\displaystyle " + _breakable(body) + "$" + number + "\\end{flushleft}"

    text = EQUATION.sub(display, _typesettable(text))
    return MATH.sub(lambda m: "$" + _breakable(m.group(1)) + "$", text)


def _text_to_html(text):
    out = html.escape(text, quote=False)
    out = HREF.sub(r'<a href="\1">\2</a>', out)  # the text is escaped already
    for command, tag in COMMANDS.items():
        out = re.sub(r"\\" + command + r"\{([^{}]*)\}", rf"<{tag}>\1</{tag}>", out)
    for tex, char in ((r"\quad ", "\u2003"), (r"\textbackslash{}", "\\"), (r"\textasciitilde{}", "&#126;"), (r"\textasciicircum{}", "^"), ("---", "\u2014"),
                      ("--", "\u2013"), ("~", "\u00a0"), ("&#126;", "~"), (r"\%", "%"), (r"\&amp;", "&amp;"), (r"\_", "_"), (r"\#", "#"),
                      (r"\$", "$"), (r"\{", "{"), (r"\}", "}"), ("``", "\u201c"), ("''", "\u201d")):
        out = out.replace(tex, char)
    return out


def _math_to_html(formula, display=False):
    try:
        from latex2mathml.converter import convert
    except ImportError:
        raise MissingExtraError("the HTML report needs latex2mathml: pip install 'rprsym[report]'") from None
    # plain parentheses: MathML's stretchy fences space every sin( ) apart
    return convert(_breakable(formula.strip()), display="block" if display else "inline")


def to_html(text):
    """Report markup -> HTML (a string of trusted markup): text escaped, math as MathML."""
    parts = []
    pos = 0
    for eq in EQUATION.finditer(text):
        parts.append(_inline_to_html(text[pos:eq.start()]))
        tag = f'<span class="tag">({html.escape(eq.group(1))})</span>' if eq.group(1) else ""
        parts.append('<div class="equation">' + _math_to_html(eq.group(2), display=True) + tag + "</div>")
        pos = eq.end()
    parts.append(_inline_to_html(text[pos:]))
    return "".join(parts)


def _inline_to_html(text):
    parts, pos = [], 0
    for m in MATH.finditer(text):
        parts.append(_text_to_html(text[pos:m.start()]))
        formula = _math_to_html(m.group(1))
        # MathML does not wrap lines: a long formula scrolls inside the paragraph instead of overflowing it
        parts.append(f'<span class="long-math">{formula}</span>' if len(m.group(1)) > LONG_FORMULA else formula)
        pos = m.end()
    parts.append(_text_to_html(text[pos:]))
    return "".join(parts)


MATH_TEXT = {r"\le": "<=", r"\ge": ">=", r"\ne": "!=", r"\partial": "d", r"\times": "x", r"\to": "->", r"\pm": "+-",
             r"\cdot": "*", r"\left": "", r"\right": ""}


def _math_to_text(match):
    formula = re.sub(r"\\(?:quad|,|;|!)\s?", " ", match.group(1))
    formula = re.sub(r"\\(?:mathbf|mathrm|operatorname|text)\{([^{}]*)\}", r"\1", formula)  # fonts: keep the letters
    formula = re.sub(r"\\[a-zA-Z]+", lambda m: MATH_TEXT.get(m.group(0), m.group(0)[1:]), formula)  # \rho_1 -> rho_1, \le -> <=
    return re.sub(r" +", " ", formula.replace("_", "").replace("{", "").replace("}", ""))


def to_text(text):
    """Markup -> plain text: math without its markup ($Q_0$ -> Q0), commands dropped, ASCII quotes,
    escaped specials (\\%, \\{, \\textbackslash{}) back to their characters."""
    held = {}
    for tex in TEX_SPECIAL.values():
        held[tex] = chr(0xE000 + len(held))  # private-use placeholders survive the stripping of commands and braces
        text = text.replace(tex, held[tex])
    out = MATH.sub(_math_to_text, text)
    out = HREF.sub(r"\2", out)
    out = re.sub(r"\\(?:" + "|".join(COMMANDS) + r")\{([^{}]*)\}", r"\1", out)
    for tex, char in ((r"\quad ", "  "), ("---", "-"), ("--", "-"), ("~", " "), ("``", '"'), ("''", '"')):
        out = out.replace(tex, char)
    out = re.sub(r"\\[a-zA-Z]+\s?", "", out).replace("{", "").replace("}", "")
    for tex, placeholder in held.items():
        out = out.replace(placeholder, TEX_SPECIAL_CHAR[tex])
    return out
