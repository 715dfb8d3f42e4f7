"""From simulation to a real robot (``stage=deploy``): the real hand's drive commands fitted to a rollout
(:mod:`.hand_fit`, through the hand's :mod:`.coupling`), arm joint trajectories by differential IK (:mod:`.arm`,
:mod:`.arm_ik`), and an open-loop replay of both in MuJoCo that checks them (:mod:`.replay`)."""
