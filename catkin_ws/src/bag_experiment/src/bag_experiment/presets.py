"""What the experiment sets on top of a method's file (bag_perception/config/<name>.yaml, read
by bag_perception.methods), for the nodelets (~preset) and grasp_cli (--preset) alike."""
from .methods import experiment_methods

# The experiment's scenes hold blood bags only, so seal_aware's bag priors (its seam flange
# and port check, bag_perception's seal_bag_priors) apply without a detector box: set on top
# of the preset for every method that predicts the seal, in grasp_cli and in the nodelets.
BAG_SCENE_PARAMETERS = {"seal_bag_priors": 1}
# The strategy (bag_perception's scoring) that predicts each candidate's seal.
SEAL_PREDICTING_STRATEGY = "seal_aware"


def method_named(name):
    """The method (or perception: a method's name) `name`; KeyError naming the folder's methods."""
    found = {m.name: m for m in experiment_methods()}
    if name not in found:
        raise KeyError(f"no method {name!r}; methods: {sorted(found)}")
    return found[name]


def predicts_seal(name):
    """Whether the method's strategy predicts each candidate's seal (seal_aware): then it
    publishes a grasp pose only for a candidate it predicts will seal."""
    return method_named(name).strategy == SEAL_PREDICTING_STRATEGY


def scene_parameters(name):
    """The parameters the experiment sets on top of method `name`'s file ({} for most)."""
    return dict(BAG_SCENE_PARAMETERS) if predicts_seal(name) else {}


def fusion_frames(name):
    """Frames the method fuses per pixel before preprocessing (1 = none)."""
    return method_named(name).fusion_frames
