"""Tables of strings for the terminal (aligned columns) and for Markdown."""


def plain(lines, left=1):
    """Rows of cells as aligned columns: the first ``left`` columns flush left, the rest flush right."""
    widths = [max(len(line[i]) for line in lines) for i in range(len(lines[0]))]
    return "\n".join("  ".join(cell.ljust(w) if i < left else cell.rjust(w)
                               for i, (cell, w) in enumerate(zip(line, widths))).rstrip() for line in lines)


def markdown(lines):
    """Rows of cells (the first is the header) as a Markdown table."""
    return "\n".join(["| " + " | ".join(lines[0]) + " |", "|" + " --- |" * len(lines[0])]
                     + ["| " + " | ".join(line) + " |" for line in lines[1:]])
