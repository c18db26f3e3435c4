# The lab's task set (reference/aliengo.md "Their task set"; datasets/configs/scenarios/lab_*.yaml)
# with both controllers: the nominal MPC on the static arm and the ARMPC on the observer's
# end-effector force. Each task is its own base scenario (the base_scenario axis).
#   zimp campaign datasets/campaigns/lab.yaml [--jobs N]
campaign:
  name: lab
  axes:
    - name: task
      key: base_scenario
      values: [../configs/scenarios/lab_locomotion.yaml, ../configs/scenarios/lab_rough_terrain.yaml,
               ../configs/scenarios/lab_disturbance_rejection.yaml, ../configs/scenarios/lab_disturbance_sinusoidal.yaml,
               ../configs/scenarios/lab_pull_release.yaml]
      labels: [locomotion, rough_terrain, disturbance_rejection, disturbance_sinusoidal, pull_release]
    - {name: controller, key: scenario.controller,
       values: [../configs/controller.yaml, ../configs/controller_armpc_observer.yaml], labels: [nominal, armpc_observer]}
  group_by: [task, controller]
