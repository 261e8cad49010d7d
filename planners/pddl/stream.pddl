; Streams of the TIAGo block domain: samplers, inverse kinematics, motion planners and collision
; tests. Each :stream is a Python generator (planners/tiago_streams.py, method named like the stream
; with '-' as '_'); a stream without :outputs is a test. Facts certified here ground domain.pddl.
(define (stream tiago-push)
  (:stream sample-pose
    :inputs (?o ?r)
    :domain (and (Graspable ?o) (Stackable ?o ?r))
    :outputs (?p)
    :certified (and (Pose ?o ?p) (Supported ?o ?p ?r)))

  ; where to push a block from a pose on the table: into ?r, or to a stop on the table on the way
  (:stream sample-push-goal
    :inputs (?o ?p1 ?r)
    :domain (and (Alignable ?o) (Supported ?o ?p1 table) (Stackable ?o ?r))
    :outputs (?p2)
    :certified (and (Pose ?o ?p2) (Supported ?o ?p2 ?r) (PushGoal ?o ?p1 ?p2)))

  (:stream sample-grasp
    :inputs (?o)
    :domain (Graspable ?o)
    :outputs (?g)
    :certified (Grasp ?o ?g))

  ; gripper side surface behind the block at ?p1, orthogonal to the push from ?p1 to ?p2
  (:stream sample-align
    :inputs (?o ?p1 ?p2)
    :domain (PushGoal ?o ?p1 ?p2)
    :outputs (?a)
    :certified (Alignment ?o ?p1 ?p2 ?a))

  ; base pose + torso + arm for a grasp, and the arm trajectory home -> grasp
  (:stream inverse-kinematics
    :inputs (?o ?p ?g)
    :domain (and (Pose ?o ?p) (Grasp ?o ?g))
    :outputs (?q ?t)
    :certified (and (BConf ?q) (ATraj ?t) (Kin ?o ?p ?g ?q ?t) (GraspBase ?o ?g ?q)))

  ; the same from a base configuration sampled for this block and grasp elsewhere (pick and place
  ; without moving the base)
  (:stream inverse-kinematics-at-base
    :inputs (?o ?p ?g ?q)
    :domain (and (Pose ?o ?p) (GraspBase ?o ?g ?q) (InReach ?o ?p ?g ?q))
    :outputs (?t)
    :certified (and (ATraj ?t) (Kin ?o ?p ?g ?q ?t)))

  ; base pose + torso + arm for an alignment, and the arm trajectory home -> alignment
  (:stream inverse-reachable-kinematics
    :inputs (?o ?p1 ?p2 ?a)
    :domain (Alignment ?o ?p1 ?p2 ?a)
    :outputs (?q ?t)
    :certified (and (BConf ?q) (ATraj ?t) (AlignKin ?o ?p1 ?a ?q ?t)))

  ; the scripted push: joint interpolation from the alignment to the configuration that would put
  ; the block at ?p2 if it were attached, then back home
  (:stream plan-push-motion
    :inputs (?o ?p1 ?p2 ?a ?q ?t1)
    :domain (and (Alignment ?o ?p1 ?p2 ?a) (AlignKin ?o ?p1 ?a ?q ?t1))
    :outputs (?t2)
    :certified (and (ATraj ?t2) (PushMotion ?o ?p1 ?p2 ?t1 ?t2)))

  ; differential-drive base path with the arm at home
  (:stream plan-base-motion
    :inputs (?q1 ?q2)
    :domain (and (BConf ?q1) (BConf ?q2))
    :outputs (?t)
    :certified (and (BTraj ?t) (BaseMotion ?q1 ?t ?q2)))

  ; the grasp at ?p within the arm's reach band from base ?q (a planar test before the IK above)
  (:stream test-reach-at-base
    :inputs (?o ?p ?g ?q)
    :domain (and (Pose ?o ?p) (GraspBase ?o ?g ?q))
    :certified (InReach ?o ?p ?g ?q))

  (:stream test-cfree-pose-pose
    :inputs (?o ?p ?o2 ?p2)
    :domain (and (Pose ?o ?p) (Pose ?o2 ?p2))
    :certified (CFreePosePose ?o ?p ?o2 ?p2))

  (:stream test-cfree-traj-pose
    :inputs (?t ?o2 ?p2)
    :domain (and (ATraj ?t) (Pose ?o2 ?p2))
    :certified (CFreeTrajPose ?t ?o2 ?p2))
)
