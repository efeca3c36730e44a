"""``report.html``: the same blocks as ``report.md``, as one self-contained HTML page.

Written by hand (no Markdown dependency): every text is escaped, inline ``code`` spans
from the Markdown text become ``<code>``, figures are embedded as base64 ``data:`` URIs so
the page can be mailed or archived alone.
"""

from __future__ import annotations

import base64
import html
import mimetypes
import re
from collections.abc import Mapping, Sequence

from servoelastic.report.content import Block, Bullets, Heading, Image, Paragraph, Table

_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 60rem; margin: 2rem auto;
       padding: 0 1rem; line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 0.8rem 0; }
th, td { border: 1px solid #bbb; padding: 0.25rem 0.6rem; text-align: left; }
th { background: #f0f0f0; }
figure { margin: 1rem 0; }
figure img { max-width: 100%; }
figcaption { font-style: italic; font-size: 0.9rem; }
code { background: #f4f4f4; padding: 0 0.2rem; }
"""


def _inline(text: str) -> str:
    escaped = html.escape(text, quote=False)
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", escaped)


def render_html(
    blocks: Sequence[Block],
    title: str = "servoelastic report",
    figures: Mapping[str, bytes] | None = None,
) -> str:
    """A standalone HTML page of the report blocks.

    Parameters
    ----------
    blocks : sequence of Block
    title : str
    figures : mapping of str to bytes, optional
        The image files' contents by the name an :class:`Image` block gives; each is
        embedded as a ``data:`` URI. An image without contents here is left out (the page
        never points at a file beside it).
    """
    contents = figures or {}
    body: list[str] = []
    for block in blocks:
        if isinstance(block, Heading):
            level = min(max(block.level, 1), 6)
            body.append(f"<h{level}>{_inline(block.text)}</h{level}>")
        elif isinstance(block, Paragraph):
            body.append(f"<p>{_inline(block.text)}</p>")
        elif isinstance(block, Bullets):
            items = "".join(f"<li>{_inline(item)}</li>" for item in block.items)
            body.append(f"<ul>{items}</ul>")
        elif isinstance(block, Table):
            head = "".join(f"<th>{_inline(h)}</th>" for h in block.headers)
            rows = "".join(
                "<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>"
                for row in block.rows
            )
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif isinstance(block, Image):
            if block.path not in contents:
                continue
            src = _data_uri(block.path, contents[block.path])
            alt = html.escape(block.caption, quote=True)
            body.append(
                f'<figure><img src="{src}" alt="{alt}">'
                f"<figcaption>{_inline(block.caption)}</figcaption></figure>"
            )
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n"
        + "\n".join(body)
        + "\n</body>\n</html>\n"
    )


def _data_uri(name: str, data: bytes) -> str:
    kind = mimetypes.guess_type(name)[0] or "application/octet-stream"
    return f"data:{kind};base64,{base64.b64encode(data).decode('ascii')}"


__all__ = ["render_html"]
