"""A peer's source code, which is never part of tetcast: where the user says it is, checked to be
at the commit tetcast's edits are written for, exported from that commit, and edited at build time.

Every peer built from source (the authors' code, the original ZSweep) is described by one
``PinnedSource``; the edits are ``Edit``s, one anchored line each.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path


class PeerUnavailable(RuntimeError):
    """The peer cannot be run here (no source, patch does not apply, build failed); its rows are
    marked with this message."""


class PeerSourceError(RuntimeError):
    """A source was given but cannot be used (missing, not git, another commit): an error whatever
    ``strict`` says, since the user asked for this peer and would otherwise get rows marked absent."""


@dataclass(frozen=True)
class Edit:
    file: str
    anchor: str  # a whole line of the pinned source (stripped), which must occur exactly once
    replacement: str  # the lines that replace it
    why: str


def edits_digest(edits: Iterable[Edit], *extra: bytes) -> str:
    """Identifies the edits (and whatever else a build depends on), so that a build made with
    others is rebuilt."""
    h = hashlib.sha256()
    for e in edits:
        h.update(f"{e.file}\0{e.anchor}\0{e.replacement}\0".encode())
    for x in extra:
        h.update(x)
    return h.hexdigest()[:12]


def apply_edits(src_dir: str | os.PathLike[str], edits: Sequence[Edit]) -> None:
    """Applies ``edits`` in place, keeping each anchor's indent; PeerUnavailable naming the file and
    the line where an anchor does not occur exactly once (a source that is not the pinned commit's)."""
    src_dir = Path(src_dir)
    texts: dict[str, list[str]] = {}
    for e in edits:
        path = src_dir / e.file
        if e.file not in texts:
            if not path.exists():
                raise PeerUnavailable(f"the patch does not apply: {path} does not exist")
            texts[e.file] = path.read_text(encoding="latin-1").split("\n")
        lines = texts[e.file]
        hits = [i for i, line in enumerate(lines) if line.strip() == e.anchor]
        if len(hits) != 1:
            raise PeerUnavailable(f"the patch does not apply: {path} has {len(hits)} lines '{e.anchor}' "
                                  f"(expected exactly one; edit: {e.why})")
        line = lines[hits[0]]
        indent = line[: len(line) - len(line.lstrip())]
        lines[hits[0]: hits[0] + 1] = [indent + r for r in e.replacement.split("\n")]
    for name, lines in texts.items():
        (src_dir / name).write_text("\n".join(lines), encoding="latin-1")


def git_where(source: Path) -> list[str]:
    """git's arguments for a checkout (``source/.git``) or a bare repository or mirror (``source``)."""
    return ["-C", str(source)] if (source / ".git").exists() else ["--git-dir", str(source)]


@dataclass(frozen=True)
class PinnedSource:
    what: str  # for messages: "authors' source", "ZSweep source"
    commit: str  # the commit tetcast's edits and inputs are written for
    env: str  # the environment variable that may name the source
    config_key: str  # the config key that may name it
    repository: str  # the public repository, for messages
    written_for: str = "edits and inputs"

    def from_settings(self, configured: str | None, environ: Mapping[str, str] = os.environ) -> str | None:
        """The configured source wins over the environment variable; None when neither is set."""
        for value in (configured, environ.get(self.env)):
            if value not in (None, ""):
                return str(value)
        return None

    def check(self, source: str | os.PathLike[str]) -> Path:
        """The source folder if it is a git checkout or repository whose HEAD is the pinned commit;
        PeerSourceError naming what is wrong otherwise."""
        src = Path(source).expanduser()
        if not src.exists():
            raise PeerSourceError(f"{self.what} {src} does not exist (set {self.config_key} or {self.env} to a "
                                  f"checkout or mirror of {self.repository})")
        proc = subprocess.run(["git", *git_where(src), "rev-parse", "HEAD"], capture_output=True, text=True)
        if proc.returncode != 0:
            raise PeerSourceError(f"{self.what} {src} is not a git checkout or repository, so its commit cannot be "
                                  f"checked: {(proc.stderr.strip().splitlines() or ['git failed'])[-1]}")
        head = proc.stdout.strip()
        if head != self.commit:
            raise PeerSourceError(f"{self.what} {src} is at commit {head}, but tetcast's {self.written_for} are "
                                  f"written for commit {self.commit}; check out that commit")
        return src

    def export(self, source: Path, dest: Path) -> None:
        """The pinned commit's files (not a work tree's, which may be edited) into ``dest``."""
        dest.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", *git_where(source), "archive", "--format=tar", self.commit],
                                 capture_output=True)
        if archive.returncode != 0:
            raise PeerUnavailable(f"git archive of {self.commit} in {source} failed: "
                                  f"{archive.stderr.decode(errors='replace').strip()}")
        untar = subprocess.run(["tar", "-x", "-C", str(dest)], input=archive.stdout, capture_output=True)
        if untar.returncode != 0:
            raise PeerUnavailable(f"cannot unpack the {self.what} into {dest}: "
                                  f"{untar.stderr.decode(errors='replace').strip()}")


def binary_from_status(status_file: str | os.PathLike[str], what: str) -> Path:
    """The program a peer's build job recorded as built in ``status_file``; PeerUnavailable with the
    job's reason when it was not built, or when the record or the program is gone."""
    try:
        st = json.loads(Path(status_file).read_text(encoding="utf-8"))
    except OSError:
        raise PeerUnavailable(f"no build record {status_file} (the stage's build job did not run)") from None
    if st.get("status") != "built":
        raise PeerUnavailable(st.get("reason", f"{what} was not built"))
    binary = Path(st["binary"])
    if not binary.exists():
        raise PeerUnavailable(f"{binary} (built earlier) is gone; rerun the stage's build job")
    return binary
