"""One module per part of the page, in the page's order. Each section adds the runs it needs
(`add_jobs`) and, once they are done, writes its data, its figures and its text (`report`)."""

from .curve import Curve
from .fleets import Fleets
from .goals import Issue15Goals
from .lap_figures import LapFigures
from .mb import FiveBuoys
from .multi import ThreeBuoys
from .mve import EnergyVersusLaps
from .policies import Policies
from .quality import Quality
from .replan import ReplanLatency
from .risk import WindRisk
from .qve import EnergyVersusData
from .scaling import Scaling
from .transits import LongTransits

# The page's order; the keys are how sections find each other's runs.
SECTIONS = [("qve", EnergyVersusData), ("curve", Curve), ("mve", EnergyVersusLaps),
            ("laps", LapFigures), ("multi", ThreeBuoys), ("mb", FiveBuoys),
            ("scaling", Scaling), ("quality", Quality), ("goals", Issue15Goals),
            ("transits", LongTransits), ("risk", WindRisk),
            ("replan", ReplanLatency), ("policies", Policies), ("fleets", Fleets)]
