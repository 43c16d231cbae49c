"""python -m skillfmu_validation.experiments.kinesthetic_refinement"""

import sys

from ... import experiment
from .. import kinesthetic_refinement

sys.exit(experiment.main(kinesthetic_refinement))
