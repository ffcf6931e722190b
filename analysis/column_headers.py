"""The header a reader sees for a table column: words instead of the CSV's machine names.

The CSV keeps the machine names (``pct_vf_dr_thesis``, ``vfray_mb``): scripts read it by them. The
Markdown and the LaTeX writers (analysis/tables.py) print ``header(column)``: "% of VF data reads
(thesis)", "VF-Ray memory (MiB)". A name this module does not know is printed as it is, so a new
column is never hidden, only unexplained until it gets its words here.

Names are resolved in this order: an exact entry of ``HEADERS``; a ``thesis_`` prefix or a
``_thesis`` / ``_host`` suffix around a known name; a renderer's name followed by a quantity of
``RENDERER_QUANTITIES`` (optionally ``_t<N>_`` for N threads), as the wide tables 7.2 to 7.5 and
the performance summary build their columns.
"""

from __future__ import annotations

import re

HEADERS = {
    # what a row is
    "dataset": "dataset", "mesh": "mesh", "size": "image size", "algorithm": "renderer", "renderer": "renderer",
    "option": "option", "settings": "settings", "subset": "faces", "geometry": "cache geometry", "case": "case",
    "precision": "precision", "threads": "threads", "work_split": "work split", "peer": "peer",
    "peer_version": "peer version", "function": "function", "metric": "event", "quantity": "quantity",
    "event": "event", "valgrind_event": "Valgrind event", "claim": "claim", "statement": "statement",
    "run": "run", "rounds": "rounds", "repetitions": "repetitions",
    # dataset sizes
    "vertices": "vertices", "faces": "faces", "tets": "tetrahedra", "boundary_faces": "boundary faces",
    # cache study
    "count": "count", "pct_vf_dr": "% of VF data reads", "pct_main_dr": "% of program data reads",
    "simulated": "simulated caches", "recorded": "recorded", "frame_total": "frame total",
    "description": "description", "evfray": "EVF-Ray", "teste": "Teste", "difference": "difference",
    "difference_pct": "difference (% of EVF-Ray)",
    # time, memory, work
    "time_s": "frame time (s)", "frame_s": "frame time (s)", "frame_cpu_s": "frame CPU time (s)",
    "frame_wall_s": "frame wall time (s)", "frame_s_min": "fastest frame (s)", "frame_s_max": "slowest frame (s)",
    "preprocess_s": "preprocessing (s)", "authors_s": "authors' code (s)", "peer_frame_s": "peer frame time (s)",
    "peer_first_frame_s": "peer first frame (s)", "bytes_total": "bytes", "memory_bytes": "bytes",
    "peak_rss_bytes": "peak RSS (bytes)", "peak_rss_frame_bytes": "peak RSS of the frame (bytes)",
    "peer_peak_rss_bytes": "peer peak RSS (bytes)", "tet_steps": "tet steps", "rays": "rays",
    "msteps_per_s": "million tet steps/s", "ir_per_step": "instructions/step", "bytes_ratio": "bytes ratio",
    "vs_evfray": "speed vs evfray", "vs_authors": "speed vs authors' code", "vs_vtk_bunyk": "speed vs VTK Bunyk",
    "ir_vs_authors": "authors' instructions/step ratio", "speedup": "speedup",
    "ratio_min": "ratio (min)", "ratio_median": "ratio (median)", "ratio_max": "ratio (max)",
    "ratio_basis": "ratio of", "speed_ratio": "speed ratio",
    "steps": "tet steps", "steps_per_s": "tet steps/s", "bytes_per_tet": "bytes/tet", "bytes_per_pixel": "bytes/pixel",
    "d1_misses_per_step": "D1 misses/step", "ll_misses_per_step": "LL misses/step", "load_s": "reading (s)",
    "memory_estimate_bytes": "estimated bytes",
    # fitted exponents
    "against": "against", "fixed": "held fixed", "points": "points", "x_min": "from", "x_max": "to",
    "exponent": "exponent", "spread_min": "least local slope", "spread_max": "greatest local slope",
    "steps_per_s_max_over_min": "tet steps/s, greatest over least",
    # the frame divided between processes (analysis/cluster.py)
    "processes": "processes", "cores": "cores", "cores_shared": "processes share cores", "mode": "division",
    "balance": "balance", "efficiency": "efficiency", "load_imbalance": "load imbalance (max/mean busy)",
    "idle_s": "idle time (s)", "bytes_sent": "bytes sent", "items": "work items",
    "peak_rss_bytes_per_process": "peak RSS per process (bytes)",
    "frame_bytes_per_process": "renderer bytes per process",
    # the model of many nodes (analysis/stages/cluster_model.py)
    "network": "network", "latency_us": "latency L (us)", "overhead_us": "overhead o (us)",
    "bandwidth_gbyte_s": "bandwidth (GB/s)", "processes_exceed_items": "more processes than items",
    "item_seconds_total": "items' total (s)", "largest_item_s": "largest item (s)", "setup_s": "set-up (s)",
    "first_item_extra_s": "first item's extra (s)", "predicted_frame_s": "predicted frame (s)",
    "predicted_speedup": "predicted speedup", "predicted_efficiency": "predicted efficiency",
    "compute_s": "compute (s)", "queue_s": "queue (s)", "exchange_s": "run exchange (s)",
    "composite_s": "compositing (s)", "gather_s": "gather (s)", "sync_s": "barriers (s)",
    "communication_share": "communication share", "compositing_share": "compositing share",
    "predicted_bytes_sent": "predicted bytes sent", "predicted_load_imbalance": "predicted load imbalance",
    "measured_frame_s": "measured frame (s)", "measured_bytes_sent": "measured bytes sent",
    "measured_efficiency": "measured efficiency", "measured_load_imbalance": "measured load imbalance",
    "machine_stretch": "machine's stretch", "measured_speedup": "measured speedup",
    "error_pct": "frame error (%)", "speedup_error_pct": "speedup error (%)", "bytes_error_pct": "bytes error (%)",
    "slurm_frame_s": "SLURM frame (s)", "slurm_missing_reason": "why no SLURM time",
    "image_bytes_source": "tile bytes from", "basis": "basis", "bytes_per_tet": "bytes a tet",
    "replicated_mib": "every process holds (MiB)", "nodes": "nodes", "node_gib": "node memory (GiB)",
    "largest_tets": "largest mesh (tets)",
    # image error
    "rmse": "RMSE", "rmse_255": "RMSE (1/255)", "max_error_255": "max error (1/255)", "psnr_db": "PSNR (dB)",
    "share_over_1_255": "share over 1/255", "share_within_2": "share within 2/255", "pixels_lost": "pixels lost",
    "pixels_covered": "pixels covered", "rays_lost": "rays lost", "off_reference": "off the reference",
    "peer_off_reference": "peer off the reference", "lit_tetcast_only": "lit by tetcast only",
    "lit_peer_only": "lit by the peer only",
    "rmse_same_integrator_255": "RMSE, same integrator (1/255)",
    "max_error_same_integrator_255": "max error, same integrator (1/255)",
    "pixels_lost_same_integrator": "pixels lost, same integrator",
    # the thesis beside ours
    "thesis_name": "thesis name", "thesis_printed": "thesis (as printed)", "thesis_ocr_flags": "thesis OCR flags",
    "thesis_ocr": "thesis OCR note", "thesis_match": "matches the thesis", "thesis_note": "thesis note",
    "thesis_pct": "thesis %", "thesis_dataset": "thesis dataset", "description_thesis": "thesis description",
    # verdicts, gaps and provenance
    "verdict": "verdict", "evidence": "evidence", "status": "status", "source": "measured by",
    "missing_reason": "why missing", "evidence_note": "note",
    "git_commit": "commit", "git_dirty": "uncommitted changes", "config": "config",
    "dataset_sha256": "dataset sha256", "compiler": "compiler", "cpu": "CPU", "date": "date (UTC)",
}  # fmt: skip

RENDERERS = {
    "vfray": "VF-Ray", "evfray": "EVF-Ray", "evfray-teste": "Teste", "evfray_teste": "Teste", "teste": "Teste",
    "evfray-fast": "evfray-fast", "evfray_fast": "evfray-fast", "meray": "ME-Ray", "emeray": "EME-Ray",
    "bunyk": "Bunyk", "zsweep": "ZSweep", "reference": "reference", "authors": "authors' code",
}  # fmt: skip

# <renderer>_<quantity>: the renderer's name, then these words
RENDERER_QUANTITIES = {
    "s": "time (s)", "mb": "memory (MiB)", "pct": "(%)", "vs_authors": "speed vs authors' code",
    "vs_vtk_bunyk": "speed vs VTK Bunyk", "msteps_per_s": "million tet steps/s", "ir_per_step": "instructions/step",
    "bytes_ratio": "bytes ratio", "ir_vs_authors": "authors' instructions/step ratio", "speedup": "speedup",
    "tiles_speedup": "speedup, image tiles",
}  # fmt: skip

QUALIFIERS = {"_thesis": "thesis", "_host": "host geometry"}

_THREADS = re.compile(r"t(\d+)_(.+)")


def _qualified(words: str, qualifier: str) -> str:
    """"VF-Ray memory (MiB)" and "thesis" make "VF-Ray memory (MiB, thesis)", not two brackets."""
    return f"{words[:-1]}, {qualifier})" if words.endswith(")") else f"{words} ({qualifier})"


def _known(column: str) -> str | None:
    """The words for ``column``, or None when no rule knows it."""
    if column in HEADERS:
        return HEADERS[column]
    for suffix, words in QUALIFIERS.items():
        if column.endswith(suffix) and (base := _known(column[: -len(suffix)])) is not None:
            return _qualified(base, words)
    if column.startswith("thesis_") and (base := _known(column[len("thesis_"):])) is not None:
        return _qualified(base, "thesis")
    # longest renderer name first: evfray-fast before evfray
    for name in sorted(RENDERERS, key=len, reverse=True):
        if not column.startswith(name + "_"):
            continue
        rest = column[len(name) + 1 :]
        threads = ""
        if (m := _THREADS.fullmatch(rest)) is not None:
            threads, rest = f", {m.group(1)} threads", m.group(2)
        if rest in RENDERER_QUANTITIES:
            return f"{RENDERERS[name]} {RENDERER_QUANTITIES[rest]}{threads}"
    return None


def header(column: object) -> str:
    """The header printed for ``column``: its words, or its own name when none are known."""
    text = str(column)
    words = _known(text)
    return text if words is None else words
