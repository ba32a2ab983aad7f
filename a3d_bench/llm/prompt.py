"""The prompt of the A3D paper's appendix ("Prompt Design"), with a description for each task.

`{object_name}` is the furniture type in words; the task description says which part the tool
moves and what the support must do. The text is the paper's, verbatim where the paper gives it
(the frame and the screw description); push, pull and pick-up follow the screw one's pattern.
"""
from __future__ import annotations

VIEW_ORDER = ("front", "back", "left", "right")  # the images' order in the prompt (0..3)

PROMPT = (
    "You will receive four RGB images showing a robotic workspace from the front, back, left, and right "
    "perspectives, in that order. The scene depicts a human hand (simulated by another robot) and a robot arm "
    "working together to assemble a {object_name}. The current task is to {task_specific_description}.\n\n"
    "First, you must identify the precise location and boundaries of the target object in each image—remember it "
    "typically has a color that contrasts strongly with the background and is usually near the center of the "
    "frame. Once you have localized the object, choose the single best interaction point on its surface.\n\n"
    "Your goal is to identify the single best point for the robot arm to interact with to successfully assist the "
    "human hand. Analyze all four images for full context, but your final output must be a three-element tuple "
    "indicating:\n"
    "1. Which image (use 0 for front, 1 for back, 2 for left, 3 for right)\n"
    "2. The row index (pixel row)\n"
    "3. The column index (pixel column)\n\n"
    "The chosen point must lie on the target object and represent a stable, effective location for the robot's "
    "gripper to apply force or grasp. Double-check that your selected point truly fulfills the task's requirements "
    "before answering.\n\n"
    "You must return **only** the 3-tuple. No additional text or explanation.\n\n"
    "For example: (0, 412, 351)"
)

TASK_DESCRIPTIONS = {
    "screw": ("assist with a screwing task. The human hand is actively screwing a part (e.g., a leg) into the main "
              "body of the {object_name}. To prevent the main body from rotating, the robot arm needs to apply "
              "counter-pressure by firmly holding or bracing the main body. Identify the best point on the main body "
              "for the robot to press against to provide this stability"),
    "push": ("assist with a pushing task. The human hand is pushing a part (a drawer or a sliding door) into the "
             "main body of the {object_name}. To prevent the main body from sliding or turning, the robot arm needs to "
             "block it from the side it is pushed toward. Identify the best point on the main body for the robot to "
             "brace against to provide this stability"),
    "pull": ("assist with a pulling task. The human hand is pulling a part (a drawer, a sliding door or a peg) out of "
             "the main body of the {object_name}. To prevent the main body from being dragged along or turning, the "
             "robot arm needs to hold it back. Identify the best point on the main body for the robot to brace "
             "against to provide this stability"),
    "pickup": ("assist with a lifting task. The human hand is lifting the {object_name} by one side of its rim. To "
               "keep it level while it is lifted, the robot arm needs to grasp and lift it at a second point. "
               "Identify the best point on the {object_name} for the robot to grasp"),
}


def object_name(furniture_type: str) -> str:
    return furniture_type.replace("_", " ")


def build_prompt(task: str, furniture_type: str) -> str:
    if task not in TASK_DESCRIPTIONS:
        raise ValueError(f"no LLM prompt for task {task!r}; valid: {', '.join(TASK_DESCRIPTIONS)}")
    name = object_name(furniture_type)
    return PROMPT.format(object_name=name, task_specific_description=TASK_DESCRIPTIONS[task].format(object_name=name))
