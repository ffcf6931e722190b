"""A model of the distributed frame (tetcast-mpi, docs/cluster.md) on many nodes: the frame time of P
processes, one a node, predicted from what one process measured, on a network described by LogGP.

LogGP (Alexandrov et al., 1995) prices a message of k bytes as ``o + (k - 1) G + L + o``: ``L`` the
wire latency, ``o`` the processor's overhead at each end, ``G`` the gap per byte (one over the
bandwidth). The frame is the program's sequence of phases, each priced from measured inputs
(`FrameInputs`, read from the cluster stage's jobs by analysis/cluster_model_inputs.py):

1. every process repeats the frame's set-up (transform, visible faces, their order, the tile bins):
   ``setup_s``, measured, does not shrink with P;
2. the items (groups of 16 visible faces, or image tiles), each at its measured one-process cost,
   dealt out round robin (static: process r takes items r, r + P, ...; its load is their sum) or
   taken from a shared counter (dynamic: a simulation of the queue, `dynamic_loads`, in which every
   request is a round trip to rank 0's counter and the counter serves one request at a time);
3. groups of visible faces only: every run to its pixel's owner (tiles of pixels dealt round robin),
   an ``MPI_Alltoall`` of the counts and an ``MPI_Alltoallv`` of the runs (pairwise exchange:
   ``P - 1`` steps, the bytes of the busiest sender or receiver), then the owner composites its
   runs at the measured cost of a run;
4. the finished tiles to rank 0 (``MPI_Gather`` of the sizes, ``MPI_Gatherv`` of the tiles: rank 0
   receives every other process's tiles over its one link), and rank 0 writes them into the image.

Processes beyond the machine's cores (``cores``) share a core: their computation is stretched by
``P / cores``, which is how the measured 4-process points on 2 cores are predicted; a cluster node
runs one process on a core of its own (``cores = None``).

What the model leaves out, and why: contention inside the network (a full-bisection fabric is
assumed: the all-to-all's pairwise steps do not share links), the operating system's noise, and
whether a remote fetch-and-add progresses while rank 0 renders (true of RDMA atomics; over TCP,
Open MPI's one-sided operations may wait for rank 0 to enter MPI, which would make the dynamic
balance's round trip as long as one of rank 0's items: the 10 Gb/s rows do not model that).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

RUN_BYTES = 28  # a run on the wire: item, pixel, start depth, RGBA (docs/cluster.md)
PIXEL_BYTES = 16  # a finished pixel: RGBA in float


@dataclass(frozen=True)
class Network:
    """LogGP parameters of one network, and the service time of one fetch-and-add at the counter."""
    name: str
    latency_s: float  # L
    overhead_s: float  # o
    bandwidth_bytes_per_s: float  # 1 / G
    atomic_gap_s: float  # the counter's time per request: requests queue behind each other

    @property
    def gap_per_byte_s(self) -> float:
        return 1.0 / self.bandwidth_bytes_per_s

    def message_s(self, nbytes: float) -> float:
        return 2 * self.overhead_s + self.latency_s + nbytes * self.gap_per_byte_s

    def round_trip_s(self) -> float:
        return 2 * (self.latency_s + self.overhead_s)


# The networks of the prediction. The values are typical of MPI on such networks (half the
# ping-pong time of a small message, and the large-message bandwidth MPI reaches, about 90% of the
# line rate); they are assumptions of the model, not measured here (this machine has no network).
NETWORKS = {
    # 10 Gb/s Ethernet with MPI over TCP: the kernel's TCP stack on both ends costs tens of
    # microseconds a round trip, and a remote atomic is a software handler at the target.
    "10GbE": Network("10 Gb/s Ethernet (TCP)", latency_s=12e-6, overhead_s=3e-6, bandwidth_bytes_per_s=1.12e9,
                     atomic_gap_s=5e-6),
    # 100 Gb/s InfiniBand (EDR class) with RDMA: a microsecond a message, atomics done by the adapter.
    "100Gb": Network("100 Gb/s InfiniBand (RDMA)", latency_s=1.0e-6, overhead_s=0.3e-6,
                     bandwidth_bytes_per_s=11.2e9, atomic_gap_s=0.3e-6),
}
# The measured machine: processes on one node talk through shared memory (Open MPI's vader
# transport). Used to predict the measured points; assumed values as above.
SHARED_MEMORY = Network("shared memory (this machine)", latency_s=0.4e-6, overhead_s=0.2e-6,
                        bandwidth_bytes_per_s=4e9, atomic_gap_s=0.05e-6)


@dataclass(frozen=True)
class FrameInputs:
    """What one (dataset, size, renderer, division) frame measured on one process."""
    mode: str  # "visible-faces" or "image-tiles"
    item_seconds: tuple[float, ...]  # each item's cost, in item order
    setup_s: float  # the set-up every process repeats
    runs: int  # runs the frame makes (visible faces: each goes to its pixel's owner)
    composite_s_per_run: float  # the owner's cost of compositing one run
    image_bytes: float  # bytes of the finished tiles that are not all zero (what the gather sends)
    tiles: int  # tiles of pixels (the owners' unit in visible-faces, the items in image-tiles)
    assemble_s: float  # rank 0's cost of writing the gathered tiles into the image
    other_s: float = 0.0  # the rest of the measured one-process frame (its barriers, the report)
    # What a process's first item costs beyond its one-process cost (cold caches, the frame's
    # buffers touched first): paid once by every process but rank 0, whose first item is item 0 as
    # on one process. Measured on several processes where they did not share a core.
    first_item_extra_s: float = 0.0


@dataclass(frozen=True)
class Prediction:
    processes: int
    frame_s: float
    compute_s: float  # the set-up and the items of the busiest process (stretched where cores are shared)
    queue_s: float  # the busiest process's time waiting for the counter (dynamic)
    exchange_s: float  # the all-to-all of runs (counts and runs)
    composite_s: float  # the busiest owner's compositing
    gather_s: float  # the tiles to rank 0, and rank 0 writing them
    sync_s: float  # the barriers and the small collectives
    bytes_sent: float  # all bytes the processes send each other (runs, tiles, requests)
    load_imbalance: float  # the busiest process's set-up and items over the mean

    @property
    def communication_s(self) -> float:
        return self.exchange_s + self.gather_s + self.sync_s + self.queue_s


def static_loads(costs: Sequence[float], processes: int) -> np.ndarray:
    """Each process's item seconds under the static balance: process r takes items r, r + P, ..."""
    c = np.asarray(costs, dtype=float)
    pad = (-len(c)) % processes
    return np.concatenate([c, np.zeros(pad)]).reshape(-1, processes).sum(axis=0)


def dynamic_loads(costs: Sequence[float], processes: int, net: Network,
                  first_item_extra_s: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(finish time, time spent asking) of each process under the dynamic balance: a process asks
    rank 0's counter for the next item when it is done with its last and gets the items in the
    order its requests reach the counter. A request costs a round trip to the counter (rank 0's own
    requests are local), and the counter serves one at a time (``atomic_gap_s``); a process stops
    when the counter is past the last item."""
    n = len(costs)
    finish = np.zeros(processes)
    waiting = np.zeros(processes)
    one_way = net.latency_s + net.overhead_s
    # (arrival of the request at the counter, rank): a heap of the requests in flight
    heap = [(0.0 if r == 0 else one_way, r) for r in range(processes)]
    heapq.heapify(heap)
    counter_free, nxt = 0.0, 0
    started = np.zeros(processes, dtype=bool)
    started[0] = True  # rank 0's first item is item 0, whose one-process cost has the cold start in it
    while heap:
        arrive, r = heapq.heappop(heap)
        start = max(arrive, counter_free)
        counter_free = start + net.atomic_gap_s
        reply = counter_free + (0.0 if r == 0 else one_way)
        sent = arrive - (0.0 if r == 0 else one_way)
        waiting[r] += reply - sent
        if nxt < n:
            done = reply + costs[nxt] + (0.0 if started[r] else first_item_extra_s)
            started[r] = True
            nxt += 1
            heapq.heappush(heap, (done + (0.0 if r == 0 else one_way), r))
        else:
            finish[r] = reply
    return finish, waiting


def owner_tiles_max(tiles: int, processes: int) -> int:
    """Tiles of the busiest owner (tiles dealt round robin)."""
    return math.ceil(tiles / processes)


def run_exchange_s(runs: int, tiles: int, processes: int, net: Network) -> tuple[float, float, float]:
    """(seconds, bytes sent in all, runs received by the busiest owner) of the all-to-all of runs.
    The runs are taken as spread evenly over the tiles (and so over the senders): a process keeps
    the runs of its own pixels and sends each other owner its share."""
    if processes == 1:
        return 0.0, 0.0, float(runs)
    owned_max = runs * owner_tiles_max(tiles, processes) / tiles  # runs whose pixels the busiest owner owns
    sent_total = runs * (1 - 1 / processes)  # a process keeps the runs of its own tiles: 1/P of them in all
    received_max = owned_max * (1 - 1 / processes)
    sent_max = runs / processes * (1 - 1 / processes)
    steps = processes - 1
    seconds = 2 * steps * (net.latency_s + 2 * net.overhead_s) + max(sent_max, received_max) * RUN_BYTES * \
        net.gap_per_byte_s
    return seconds, sent_total * RUN_BYTES, owned_max


def gather_s(image_bytes: float, tiles: int, processes: int, net: Network) -> tuple[float, float]:
    """(seconds, bytes) of the tiles to rank 0: the sizes by a binomial tree, then rank 0 receives
    every other owner's tiles, one message each, over its own link."""
    if processes == 1:
        return 0.0, 0.0
    owners = min(tiles, processes)
    nbytes = image_bytes * (owners - 1) / owners
    sizes = math.ceil(math.log2(processes)) * net.message_s(8)
    return sizes + net.latency_s + net.overhead_s + (owners - 1) * net.overhead_s + nbytes * net.gap_per_byte_s, nbytes


def barrier_s(processes: int, net: Network) -> float:
    """A dissemination barrier: log2 P rounds of a small message."""
    return math.ceil(math.log2(processes)) * net.message_s(0) if processes > 1 else 0.0


def predict(f: FrameInputs, processes: int, balance: str, net: Network, cores: int | None = None) -> Prediction:
    """The frame time of ``processes`` processes, one a core unless ``cores`` is fewer."""
    stretch = max(1.0, processes / cores) if cores else 1.0
    costs = np.asarray(f.item_seconds, dtype=float)
    if balance == "static":
        loads = static_loads(costs, processes)
        loads[1:min(processes, len(costs))] += f.first_item_extra_s
        finish, queue = loads, np.zeros(processes)
    elif balance == "dynamic":
        finish, queue = dynamic_loads(costs, processes, net, f.first_item_extra_s)
        loads = finish - queue
    else:
        raise ValueError(f"unknown balance {balance!r}")
    busy = (f.setup_s + loads) * stretch
    worst = int(np.argmax(busy + queue))
    compute, queue_s = float(busy[worst]), float(queue[worst])
    mean = float(np.mean(busy))
    requests = (len(costs) + processes) * 8.0 if balance == "dynamic" and processes > 1 else 0.0
    if f.mode == "visible-faces":
        exchange, run_bytes, owned_max = run_exchange_s(f.runs, f.tiles, processes, net)
        composite = owned_max * f.composite_s_per_run * stretch
    else:
        exchange, run_bytes, composite = 0.0, 0.0, 0.0
    gather, tile_bytes = gather_s(f.image_bytes, f.tiles, processes, net)
    gather += f.assemble_s
    sync = 2 * barrier_s(processes, net)  # the common start, and the agreement after the items
    frame = compute + queue_s + exchange + composite + gather + sync + f.other_s
    return Prediction(processes=processes, frame_s=frame, compute_s=compute, queue_s=queue_s, exchange_s=exchange,
                      composite_s=composite, gather_s=gather, sync_s=sync, bytes_sent=run_bytes + tile_bytes + requests,
                      load_imbalance=float(busy[worst] / mean) if mean > 0 else 1.0)


def powers_of_two(largest: int) -> list[int]:
    return [2 ** k for k in range(int(math.log2(largest)) + 1)]


def largest_mesh_tets(nodes: int, node_bytes: float, bytes_per_tet: float, replicated_bytes: float) -> float:
    """Tets that ``nodes`` nodes of ``node_bytes`` hold when the mesh is divided between them (the
    object-space division): each holds its share of the mesh at ``bytes_per_tet`` beside what every
    process holds whatever its share (the program, the image's structures). Interface faces held by
    both neighbouring parts are left out: at the parts' sizes this gives (hundreds of millions of
    tets a part) they are a small fraction of a part's tets."""
    room = node_bytes - replicated_bytes
    return max(0.0, room) * nodes / bytes_per_tet
