#!/usr/bin/env python3
"""Print the text of every figure in a `blocksim run --figures DIR` tree, read from the gnuplot
scripts DIR/<run>/<figure>.gp: per figure its title line, its note, then per panel its axis
labels and its legend entries (the format of tests/plot/figure_text_defaults.txt)."""
import glob
import os
import re
import sys

# A gnuplot string expression as blocksim writes text: '...' pieces, "'" and "\n" joined by '.'.
PIECE = r"""'[^']*'|"'"|"\\n\""""
STRING = r"(?:%s)(?:\.(?:%s))*" % (PIECE, PIECE)


def decode(expr):
    out = ''
    for piece in re.findall(PIECE, expr):
        if piece == '"\'"':
            out += "'"
        elif piece == '"\\n"':
            out += '\n'
        else:
            out += piece[1:-1]
    return out


def plain(enhanced):  # enhanced-text markup escapes (\_ \^ \{ ...) removed
    return re.sub(r'\\(.)', r'\1', enhanced)


def figure_text(run, path):
    text = open(path, encoding='utf-8').read()
    out = ['== %s.xml %s' % (run, os.path.basename(path)[:-3])]
    m = re.search(r"title (%s) enhanced font ',13'" % STRING, text)
    title = decode(m.group(1)) if m else ''
    title = title[len('{/*0.7 \\ }\n'):] if title.startswith('{/*0.7 \\ }\n') else title
    note = ''
    n = re.search(r"\n?\{/\*0\.8 (.*)\}$", title, re.S)
    if n:
        note, title = plain(n.group(1)), title[:n.start()]
    out += ['title ' + plain(title), 'note ' + note]
    drawn = text[text.index('do for [pass = 1:2] {'):]  # not the pre-pass of equal-aspect panels
    for e in re.finditer(r"(set|unset) (xlabel|ylabel)(?: (%s) noenhanced)?|\btitle (%s) noenhanced"
                         % (STRING, STRING), drawn):
        if e.group(2):
            out.append('%s %s' % (e.group(2), decode(e.group(3) or '')))
        else:
            out.append('item ' + decode(e.group(4)))
    return out


def main(root):
    lines = []
    for run in sorted(os.listdir(root)):
        for gp in sorted(glob.glob(os.path.join(root, run, '*.gp'))):
            lines += figure_text(run, gp)
    print('\n'.join(lines))


if __name__ == '__main__':
    main(sys.argv[1])
