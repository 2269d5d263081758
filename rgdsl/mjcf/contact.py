"""The contact model: MuJoCo's friction cone and contact softness, chosen per evaluation.

Bullet's contacts, the original's, are hard rows of its Gauss–Seidel solve with a Coulomb
circle for friction; MuJoCo's are soft, and its default cone is a pyramid. No MuJoCo setting
reproduces Bullet's contacts, and the settings that come closer cost more per step, so the
choice is the user's (measured in docs/fidelity.md):

``"mujoco"`` (default)
    MuJoCo's own: pyramidal cone, solref (0.02 s, 1), solimp (0.9, 0.95, 0.001, 0.5, 2), no
    noslip. The cheapest; the README designs score +2.1 / −6.5 / −7.4 % against the original
    (Flat / FrozenLake / Ridged, paper profile).
``"elliptic"``
    The Coulomb circle with 10 noslip sweeps (hard friction, as Bullet's 10 sweeps), softness
    as MuJoCo's: the one contact model measured to move the low-friction FrozenLake reward
    (−4.8 %), at 1.5–10× the cost per step.
``"hard"``
    Bullet's contact law as a MuJoCo row: solref (−0.2/dt², −1/dt) = (−11520, −240) (the
    approach velocity removed in one step, 20 % of the depth per step, ERP 0.2) with a flat
    impedance of 0.99; pyramidal cone. Passive settling within 3.1 mm of the original on the
    Flat design (14.3 mm with ``"mujoco"``).
``"hard-noslip"``
    ``"hard"`` plus 10 noslip sweeps: the closest to Bullet's contacts, 1.1–1.4× the cost.

A :class:`ContactConfig` is recorded in every result (``EvalResult.contact``) and in a
search store's evaluator identity (:meth:`ContactConfig.identity`), so results simulated with
different contact models are never reused for each other.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    import mujoco

__all__ = ["CONTACT_MODELS", "ContactConfig", "same_contact"]

Cone = Literal["pyramidal", "elliptic"]


@dataclass(frozen=True)
class ContactConfig:
    """MuJoCo's contact settings for every robot geom, terrain geom and contact pair.

    Parameters
    ----------
    cone:
        ``"pyramidal"`` (MuJoCo's default) or ``"elliptic"`` (the Coulomb circle).
    noslip_iterations:
        Sweeps of MuJoCo's noslip solver after the main solve (hard friction), 0 for none.
    impratio:
        Ratio of frictional to normal impedance.
    solref:
        Time constant and damping ratio, or with both negative a direct stiffness and damping.
    solimp:
        MuJoCo's impedance (d0, dwidth, width, midpoint, power).

    Examples
    --------
    >>> ContactConfig.of("elliptic").cone
    'elliptic'
    >>> ContactConfig().identity()
    {'cone': 'pyramidal', 'noslip_iterations': 0}
    """

    cone: Cone = "pyramidal"
    noslip_iterations: int = 0
    impratio: float = 1.0
    solref: tuple[float, float] = (0.02, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.9, 0.95, 0.001, 0.5, 2.0)

    def __post_init__(self) -> None:
        from rgdsl.diag import ConfigError

        if self.cone not in ("pyramidal", "elliptic"):
            raise ConfigError(
                f"ContactConfig.cone must be 'pyramidal' or 'elliptic', got {self.cone!r}"
            )
        if isinstance(self.noslip_iterations, bool) or not (
            isinstance(self.noslip_iterations, int) and self.noslip_iterations >= 0
        ):
            raise ConfigError(
                f"ContactConfig.noslip_iterations must be a whole number >= 0, got "
                f"{self.noslip_iterations!r}"
            )
        if not self.impratio >= 1.0:
            raise ConfigError(f"ContactConfig.impratio must be >= 1, got {self.impratio!r}")
        if len(self.solref) != 2 or len(self.solimp) != 5:
            raise ConfigError(
                f"ContactConfig.solref needs 2 numbers and solimp 5, got {list(self.solref)} "
                f"and {list(self.solimp)}"
            )
        object.__setattr__(self, "solref", tuple(float(x) for x in self.solref))
        object.__setattr__(self, "solimp", tuple(float(x) for x in self.solimp))
        object.__setattr__(self, "impratio", float(self.impratio))

    def identity(self) -> dict[str, object]:
        """The model as a store records it. A softness setting at MuJoCo's own value is left
        out, so every store made before those settings existed keeps its identity."""
        mujoco = CONTACT_MODELS["mujoco"]
        out: dict[str, object] = {"cone": self.cone, "noslip_iterations": self.noslip_iterations}
        for name in ("impratio", "solref", "solimp"):
            value = getattr(self, name)
            if value != getattr(mujoco, name):
                out[name] = list(value) if isinstance(value, tuple) else value
        return out

    @property
    def name(self) -> str | None:
        """The preset this config is (:data:`CONTACT_MODELS`), ``None`` for any other."""
        return next((n for n, c in CONTACT_MODELS.items() if c == self), None)

    def apply(self, spec: mujoco.MjSpec) -> None:
        """Set the model options and every geom's and pair's softness of ``spec``."""
        import mujoco

        spec.option.cone = getattr(mujoco.mjtCone, f"mjCONE_{self.cone.upper()}")
        spec.option.noslip_iterations = self.noslip_iterations
        spec.option.impratio = self.impratio
        for item in (*spec.geoms, *spec.pairs):
            item.solref = self.solref
            item.solimp = self.solimp

    @classmethod
    def of(cls, value: object = None) -> ContactConfig:
        """A config from itself, a preset name (:data:`CONTACT_MODELS`), a mapping of fields
        (as results and stores record it, MuJoCo's softness where left out) or ``None`` (the
        default)."""
        from rgdsl.settings import config_of

        return config_of(cls, value, "contact", _preset)


def _preset(name: str) -> ContactConfig:
    from rgdsl.diag import ConfigError

    preset = CONTACT_MODELS.get(name)
    if preset is None:
        raise ConfigError(
            f"unknown contact model {name!r}; the contact models are "
            f"{', '.join(CONTACT_MODELS)} (docs/fidelity.md compares them)."
        )
    return preset


#: the named contact models (the module docstring), default first
CONTACT_MODELS: dict[str, ContactConfig] = {
    "mujoco": ContactConfig(),
    "elliptic": ContactConfig(cone="elliptic", noslip_iterations=10),
    "hard": ContactConfig(solref=(-11520.0, -240.0), solimp=(0.99, 0.99, 0.001, 0.5, 2.0)),
    "hard-noslip": ContactConfig(
        noslip_iterations=10, solref=(-11520.0, -240.0), solimp=(0.99, 0.99, 0.001, 0.5, 2.0)
    ),
}


def same_contact(recorded: Mapping[str, object], current: Mapping[str, object]) -> bool:
    """True when two :meth:`ContactConfig.identity` records name one contact model.

    A softness setting recorded at MuJoCo's own value is the same model as one left out:
    stores made while the identity still recorded every setting describe the same physics,
    and a resume must not refuse them.

    >>> same_contact({"cone": "pyramidal", "noslip_iterations": 0, "impratio": 1.0},
    ...              ContactConfig().identity())
    True
    >>> same_contact({"cone": "elliptic", "noslip_iterations": 0}, ContactConfig().identity())
    False
    """

    from rgdsl.diag import ConfigError

    try:  # the config spells every record one way: the softness at MuJoCo's values left out
        return ContactConfig.of(recorded).identity() == ContactConfig.of(current).identity()
    except ConfigError:  # a record this rgdsl cannot read names no model it knows
        return False
