"""A user's RAO table from CSV (``from_csv``): the header states its units and its heading and phase
conventions, and the table is converted once to the package's (``seas.rao``: rad/s, MSS
headings, rad, e^{+i w t}). ``to_csv`` writes a table in the same format (rad/s, deg, rad/m,
deg, +iwt), atomically, so that ``from_csv`` reads it back to the printed digits.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from cranedrake.files.user_text import read_user_text
from cranedrake.files.yaml_strict import MAX_FILE_BYTES
from cranedrake.seas.rao import DOFS, RaoTable

#: The header keys a user's RAO CSV must give, and the values each may take.
CSV_KEYS = {
    "frequency_unit": ("rad/s", "Hz"),
    "heading_unit": ("deg", "rad"),
    "heading_convention": ("MSS",),
    "angle_unit": ("rad/m", "deg/m"),
    "phase_unit": ("deg", "rad"),
    "phase_convention": ("+iwt", "-iwt"),
}


def from_csv(path, name: str | None = None) -> RaoTable:
    """A user's RAO table from CSV:

        # frequency_unit: rad/s          (rad/s | Hz)
        # heading_unit: deg              (deg | rad)
        # heading_convention: MSS        (0 following, 90 toward starboard, 180 head)
        # angle_unit: rad/m              (rad/m | deg/m: roll, pitch, yaw per metre of wave)
        # phase_unit: deg                (deg | rad)
        # phase_convention: +iwt         (+iwt: motion = Re{A e^{i phase} a e^{+iwt}}; -iwt)
        frequency,heading,dof,amplitude,phase
        0.3,90,sway,0.95,-90
        ...

    Translations in m/m at the centre of gravity, x forward, y starboard, z down. Every
    (frequency, heading, dof) of the grid must be given once; a missing key, a missing or
    repeated grid point, a non-number or a NaN is an error naming the key or the row."""
    path = Path(path)
    header, rows = {}, []
    lines = read_user_text(path, 16 * MAX_FILE_BYTES, "RAO table").splitlines()
    body_start = 0
    for n, line in enumerate(lines):
        if line.startswith("#"):
            if ":" in line:
                key, value = line[1:].split(":", 1)
                key = key.strip()
                if key in ("source", "name"):  # free text (to_csv writes them)
                    header[key] = value.strip()
                else:
                    header[key] = value.strip().split()[0] if value.strip() else ""
            continue
        body_start = n
        break
    for key, allowed in CSV_KEYS.items():
        if key not in header:
            raise ValueError(
                f"{path}: header key '# {key}:' missing (one of {' | '.join(allowed)})"
            )
        if header[key] not in allowed:
            raise ValueError(
                f"{path}: '# {key}: {header[key]}': expected one of {' | '.join(allowed)}"
            )
    reader = csv.reader(lines[body_start:])
    columns = next(reader, None)
    expected = ["frequency", "heading", "dof", "amplitude", "phase"]
    if [c.strip() for c in (columns or [])] != expected:
        raise ValueError(
            f"{path}: line {body_start + 1}: the columns must be "
            f"{','.join(expected)}; got {columns}"
        )
    for r, row in enumerate(reader, start=body_start + 2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != 5:
            raise ValueError(f"{path}: line {r}: expected 5 fields; got {len(row)}")
        try:
            freq, head, amp, phase = (float(row[0]), float(row[1]), float(row[3]), float(row[4]))
        except ValueError:
            raise ValueError(
                f"{path}: line {r}: frequency, heading, amplitude and phase must "
                f"be numbers; got {row}"
            ) from None
        dof = row[2].strip()
        if dof not in DOFS:
            raise ValueError(f"{path}: line {r}: dof must be one of {', '.join(DOFS)}; got {dof!r}")
        if not all(math.isfinite(v) for v in (freq, head, amp, phase)) or amp < 0 or freq <= 0:
            raise ValueError(
                f"{path}: line {r}: values must be finite, frequency > 0 and "
                f"amplitude >= 0; got {row}"
            )
        rows.append((freq, head, DOFS.index(dof), amp, phase, r))
    if not rows:
        raise ValueError(f"{path}: no data rows")
    scale_f = 2 * math.pi if header["frequency_unit"] == "Hz" else 1.0
    to_rad_h = math.pi / 180 if header["heading_unit"] == "deg" else 1.0
    to_rad_p = math.pi / 180 if header["phase_unit"] == "deg" else 1.0
    to_rad_a = math.pi / 180 if header["angle_unit"] == "deg/m" else 1.0
    sign = 1.0 if header["phase_convention"] == "+iwt" else -1.0
    freqs = np.unique([row[0] for row in rows])
    heads = np.unique([row[1] for row in rows])
    rao = np.full((6, freqs.size, heads.size), np.nan + 0j)
    for freq, head, d, amp, phase, r in rows:
        i, j = np.searchsorted(freqs, freq), np.searchsorted(heads, head)
        if not np.isnan(rao[d, i, j]):
            raise ValueError(f"{path}: line {r}: ({freq:g}, {head:g}, {DOFS[d]}) given twice")
        a = amp * (to_rad_a if d >= 3 else 1.0)
        rao[d, i, j] = a * np.exp(1j * sign * phase * to_rad_p)
    missing = np.argwhere(np.isnan(rao))
    if missing.size:
        d, i, j = missing[0]
        raise ValueError(
            f"{path}: the grid point (frequency {freqs[i]:g}, heading {heads[j]:g}, "
            f"{DOFS[d]}) is missing ({len(missing)} missing in all): give every "
            "dof at every frequency and heading"
        )
    heads = np.mod(heads * to_rad_h, 2 * np.pi)
    if np.unique(np.round(heads, 12)).size != heads.size:
        raise ValueError(
            f"{path}: two headings are the same direction (e.g. 0 and 360 deg): "
            "give each direction once"
        )
    order = np.argsort(heads)
    source = f"{header['source']} ({path.name})" if header.get("source") else str(path)
    return RaoTable(
        name or header.get("name") or path.stem,
        freqs * scale_f,
        heads[order],
        rao[:, :, order],
        source=source,
    )


def to_csv(table: RaoTable, path) -> Path:
    """Write ``table`` as a CSV that ``from_csv`` reads (frequencies in rad/s, headings in
    degrees (MSS), rotations in rad/m, phases in degrees, +iwt), atomically; the header also
    carries the table's name (which ``from_csv`` reads back) and source."""
    from cranedrake.files.outputs import write_text

    lines = [
        f"# name: {table.name}",
        f"# source: {' '.join(table.source.split())}",
        "# axes: MSS (x forward, y starboard, z down); motions at the centre of gravity,",
        "#   per metre of wave amplitude: surge, sway, heave m/m; roll, pitch, yaw rad/m",
        "# frequency_unit: rad/s",
        "# heading_unit: deg",
        "# heading_convention: MSS          (0 following, 90 toward starboard, 180 head)",
        "# angle_unit: rad/m",
        "# phase_unit: deg",
        "# phase_convention: +iwt           (motion = Re{A e^{i phase} a e^{+iwt}})",
        "frequency,heading,dof,amplitude,phase",
    ]
    for i, w in enumerate(table.omega):
        for j, h in enumerate(table.heading):
            for d, name in enumerate(DOFS):
                z = table.rao[d, i, j]
                lines.append(
                    f"{w:.10g},{math.degrees(h):.10g},{name},{abs(z):.10g},"
                    f"{math.degrees(math.atan2(z.imag, z.real)):.10g}"
                )
    return write_text(path, "\n".join(lines) + "\n")
