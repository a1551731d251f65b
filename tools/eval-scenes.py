#!/usr/bin/env python3
"""Writes worlds/eval/*.sim: each shared EyeSim maze with a red can in its far region, the cell
farthest (by path) from the start. Run from the repository root; re-run when the mazes change.
The mazes themselves are copied next to the scenes so `mbl eval worlds/eval/*.sim` works in any
clone. Worlds (.wld) get hand-placed cans, listed in WORLDS below."""
import collections, os, shutil, sys

SHARED = os.path.join(os.path.dirname(__file__), '..', 'worlds', 'third_party', 'eyesim')
OUT = os.path.join(os.path.dirname(__file__), '..', 'worlds', 'eval')
MARKERS = 'SsUuDdLlRr'
# Mazes without room for the 186 mm S4Y robot.
SKIP = {'size-example.maz': '100 mm corridors'}
# (world file, can x mm, can y mm, why)
WORLDS = [
    ('hallway-sm.wld', 9500, 1300, 'the far end of the lowest hallway'),
    ('serp-sm.wld', 9500, 1300, 'the far end of the serpentine'),
    ('curved.wld', 2300, 2300, 'behind the curved obstacle on the right'),
    ('Soccer1998.wld', 2700, 1200, 'the far half of the pitch'),
]


def far_cell(lines):
    rows = [l.rstrip('\n') for l in lines]
    size = 360
    if rows and rows[-1].strip().isdigit():
        size = int(rows[-1].strip())
        rows = rows[:-1]
    top, rows = rows[0], rows[1:]
    n = len(rows)
    ch = lambda r, i: rows[r][i] if 0 <= r < n and i < len(rows[r]) else ' '
    width = max(len(r) for r in rows) // 2
    # Markers may stand at either column of a cell; an S / s start wins over the others.
    found = [(r, i // 2, rows[r][i]) for r in range(n) for i in range(len(rows[r])) if rows[r][i] in MARKERS]
    r0, k0, _ = next((m for m in found if m[2] in 'Ss'), found[0])
    start = (r0, k0)
    def open_(r, k, dr, dk):
        if dk == 1:
            return ch(r, 2 * (k + 1)) != '|'
        if dk == -1:
            return ch(r, 2 * k) != '|'
        if dr == 1:
            return ch(r, 2 * k + 1) not in '_' + 'SUDLR'
        return ch(r - 1, 2 * k + 1) not in '_' + 'SUDLR' if r > 0 else False
    dist = {start: 0}
    queue = collections.deque([start])
    while queue:
        r, k = queue.popleft()
        for dr, dk in ((0, 1), (0, -1), (1, 0), (-1, 0)):
            nr, nk = r + dr, k + dk
            if 0 <= nr < n and 0 <= nk < width and (nr, nk) not in dist and open_(r, k, dr, dk):
                dist[(nr, nk)] = dist[(r, k)] + 1
                queue.append((nr, nk))
    (r, k), d = max(dist.items(), key=lambda kv: (kv[1], -kv[0][0], kv[0][1]))
    return (k + 0.5) * size, (n - 1 - r + 0.5) * size, d, len(dist)


def main():
    os.makedirs(OUT, exist_ok=True)
    for name in sorted(os.listdir(SHARED)):
        if not name.endswith('.maz') or name in SKIP:
            continue
        shutil.copy(os.path.join(SHARED, name), os.path.join(OUT, name))
        with open(os.path.join(SHARED, name)) as f:
            x, y, d, cells = far_cell(f.readlines())
        stem = name[:-4]
        with open(os.path.join(OUT, stem + '.sim'), 'w') as f:
            f.write(f'# {name} (a shared EyeSim maze) with a red can in its far region: the cell farthest\n'
                    f'# from the start by path ({d} cells of {cells} reachable). Written by tools/eval-scenes.py.\n'
                    f'maze {name}\ncan {x:.0f} {y:.0f} 0\nrobi S4Y\n')
        print(f'{stem}: can at ({x:.0f}, {y:.0f}) mm, {d} cells from the start')
    for name, x, y, why in WORLDS:
        shutil.copy(os.path.join(SHARED, name), os.path.join(OUT, name))
        stem = name[:-4]
        with open(os.path.join(OUT, stem + '.sim'), 'w') as f:
            f.write(f'# {name} (a shared EyeSim world) with a red can in {why}.\n'
                    f'# Written by tools/eval-scenes.py.\nworld {name}\ncan {x} {y} 0\nrobi S4Y\n')
        print(f'{stem}: can at ({x}, {y}) mm')


if __name__ == '__main__':
    sys.exit(main())
