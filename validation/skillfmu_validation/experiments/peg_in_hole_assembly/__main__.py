"""python -m skillfmu_validation.experiments.peg_in_hole_assembly [--full]"""

import sys

from ... import experiment
from .. import peg_in_hole_assembly

sys.exit(experiment.main(peg_in_hole_assembly))
