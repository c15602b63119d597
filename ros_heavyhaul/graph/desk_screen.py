"""The driver's desk as a full-screen terminal application (textual): the cab's numbers of the running graph
(``desk_view``), redrawn REFRESH_HZ times a second, and the keys (``controls``). The desk's node
(nodes/desk_node.py) feeds the state in and sends the commands; nothing of ROS here."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from textual import events
from textual.app import App, ComposeResult
from textual.widgets import Static

from ros_heavyhaul.graph import desk_view as view
from ros_heavyhaul.graph.controls import DriverControls, Outcome, describe, keys_line
from ros_heavyhaul.physics.commands import Command
from ros_heavyhaul.scenario.wiring import COMMAND_IN_FORCE, PACE

REFRESH_HZ = 10.0            # the screen is redrawn this often from the newest state (at least 5 Hz: faster than a driver reads a gauge)


@dataclass
class DeskLink:
    """What the screen needs of the world outside it: where to send a command (with the simulated time it was
    pressed at), whether the run has ended (the launcher's word: its status text, or None), and whom to tell at
    once that the driver ends it (with the simulated time on the screen)."""

    send: Callable[[Command, int], None]
    ended: Callable[[], str | None]
    quit: Callable[[int], None]
    title: str


class DeskApp(App):
    """The desk. It returns (``App.run``'s value) "q" when the driver ended the run."""

    ENABLE_COMMAND_PALETTE = False
    CSS = """
    Screen { layout: vertical; }
    Static { padding: 0 1; }
    .panel { border: round $accent; height: auto; }
    #head { text-style: bold; }
    #message { color: $warning; }
    """

    def __init__(self, state: view.DeskState, controls: DriverControls, link: DeskLink):
        super().__init__()
        self.state = state
        self.controls = controls
        self.link = link
        self.limits = view.operating_limits(state.model)
        self.sent = ""
        self.t_end_s = state.model.timing.n_rounds * state.dt_s
        self.message = "waiting for the graph (discovery, then its first round) ..."
        self.last_t_ns = 0

    def compose(self) -> ComposeResult:
        yield Static(id="head")
        for name, title in (("train", "train (lead)"), ("air", "air brake (gauge)"),
                            ("traction", "traction and electric brake"),
                            ("couplers", "couplers (n = rear of vehicle n; tension and compression)"),
                            ("command", "driver's command")):
            panel = Static(id=name, classes="panel")
            panel.border_title = title
            yield panel
        yield Static(id="message")
        yield Static(keys_line(), id="keys")

    def on_mount(self) -> None:
        self.set_interval(1.0 / REFRESH_HZ, self.redraw)
        self.redraw()

    def redraw(self) -> None:
        snap = self.state.snapshot()
        ended = self.link.ended()
        pace = self.state.latest(PACE)
        lag = f"   lag {float(pace.lag_s) * 1e3:.0f} ms{' LATE' if pace.late else ''}" if pace is not None else ""
        rate = self.state.model.timing.rate
        held = f"   held to {rate:g} x real time" if rate > 0 else "   as fast as possible"
        self.query_one("#head", Static).update(f"{self.link.title}   {view.head_text(snap, self.t_end_s)}{held}{lag}")
        if snap is not None:
            self.last_t_ns = snap.step * self.state.model.timing.dt_ns
            self.query_one("#train", Static).update(view.train_text(snap))
            self.query_one("#air", Static).update(view.air_text(snap))
            self.query_one("#traction", Static).update(view.traction_text(snap))
            self.query_one("#couplers", Static).update(view.coupler_text(snap, self.limits))
            if self.message.startswith("waiting for the graph"):
                self.message = "running: the keys below drive the train"
        self.query_one("#command", Static).update(view.command_text(self.state.latest(COMMAND_IN_FORCE), self.sent))
        if ended is not None:
            self.message = f"the run has ended ({ended}); q closes the desk and prints the report"
        self.query_one("#message", Static).update(self.message)

    def on_key(self, event: events.Key) -> None:
        key = event.character if event.character and event.character.isprintable() else event.key
        event.stop()
        if key == "q":
            self.leave()
            return
        self.apply(self.controls.press(key))

    def apply(self, outcome: Outcome) -> None:
        """Send an outcome's command (stamped with the simulated time on the screen) and say what it did."""
        if outcome.command is not None:
            self.link.send(outcome.command, self.last_t_ns)
            self.sent = f"{describe(outcome.command)} at t = {self.last_t_ns * 1e-9:.2f} s"
        if outcome.text:
            self.message = outcome.text
        self.redraw()

    def joy(self, outcomes: list[Outcome], quit_: bool) -> None:
        """A /joy message's outcomes (called in the screen's thread)."""
        for o in outcomes:
            self.apply(o)
        if quit_:
            self.leave()

    def leave(self) -> None:
        self.link.quit(self.last_t_ns)
        self.exit("q")
