; TIAGo block tasks: move the base, pick and place graspable blocks, align the gripper behind a block
; that cannot be grasped and push it. Modelled on the domain of Watanabe et al. (PDDLStream, TIAGo).
; Every arm skill starts and ends with the arm at its home configuration, except that align leaves the
; gripper behind the block and the push that follows returns it home; so the base only moves with the
; arm tucked, and never between align and push (CanMove).
(define (domain tiago-push)
  (:requirements :strips :equality :negative-preconditions :derived-predicates :action-costs)
  (:predicates
    ; properties of the problem
    (Graspable ?o)
    (Alignable ?o)
    (Stackable ?o ?r)
    ; certified by streams (see stream.pddl)
    (Pose ?o ?p)
    (Supported ?o ?p ?r)
    (PushGoal ?o ?p1 ?p2)
    (Grasp ?o ?g)
    (Alignment ?o ?p1 ?p2 ?a)
    (BConf ?q)
    (ATraj ?t)
    (BTraj ?t)
    (Kin ?o ?p ?g ?q ?t)
    (GraspBase ?o ?g ?q)
    (InReach ?o ?p ?g ?q)
    (AlignKin ?o ?p ?a ?q ?t)
    (PushMotion ?o ?p1 ?p2 ?t1 ?t2)
    (BaseMotion ?q1 ?t ?q2)
    (CFreePosePose ?o ?p ?o2 ?p2)
    (CFreeTrajPose ?t ?o2 ?p2)
    ; fluents
    (AtPose ?o ?p)
    (AtGrasp ?o ?g)
    (Aligned ?o ?t)
    (HandEmpty)
    (AtBConf ?q)
    (CanMove)
    ; derived
    (On ?o ?r)
    (UnsafePose ?o ?p)
    (UnsafeATraj ?t)
  )
  (:functions (total-cost))

  (:action move_base
    :parameters (?q1 ?q2 ?t)
    :precondition (and (BaseMotion ?q1 ?t ?q2) (AtBConf ?q1) (CanMove))
    :effect (and (AtBConf ?q2) (not (AtBConf ?q1)) (not (CanMove)) (increase (total-cost) 1)))

  (:action pick
    :parameters (?o ?p ?g ?q ?t)
    :precondition (and (Graspable ?o) (Kin ?o ?p ?g ?q ?t) (AtPose ?o ?p) (HandEmpty) (AtBConf ?q)
                       (not (UnsafeATraj ?t)))
    :effect (and (AtGrasp ?o ?g) (CanMove) (not (AtPose ?o ?p)) (not (HandEmpty)) (increase (total-cost) 1)))

  (:action place
    :parameters (?o ?p ?g ?q ?t)
    :precondition (and (Kin ?o ?p ?g ?q ?t) (AtGrasp ?o ?g) (AtBConf ?q)
                       (not (UnsafePose ?o ?p)) (not (UnsafeATraj ?t)))
    :effect (and (AtPose ?o ?p) (HandEmpty) (CanMove) (not (AtGrasp ?o ?g)) (increase (total-cost) 1)))

  (:action align
    :parameters (?o ?p1 ?p2 ?a ?q ?t)
    :precondition (and (Alignable ?o) (Alignment ?o ?p1 ?p2 ?a) (AlignKin ?o ?p1 ?a ?q ?t)
                       (AtPose ?o ?p1) (HandEmpty) (AtBConf ?q) (not (UnsafeATraj ?t)))
    :effect (and (Aligned ?o ?t) (not (HandEmpty)) (not (CanMove)) (increase (total-cost) 1)))

  (:action push
    :parameters (?o ?p1 ?p2 ?t1 ?t2)
    :precondition (and (PushMotion ?o ?p1 ?p2 ?t1 ?t2) (Aligned ?o ?t1) (AtPose ?o ?p1)
                       (not (UnsafePose ?o ?p2)) (not (UnsafeATraj ?t2)))
    :effect (and (AtPose ?o ?p2) (not (AtPose ?o ?p1)) (not (Aligned ?o ?t1)) (HandEmpty) (CanMove)
                 (increase (total-cost) 1)))

  (:derived (On ?o ?r)
    (exists (?p) (and (Supported ?o ?p ?r) (AtPose ?o ?p))))

  ; a pose that collides with another object where that object is now
  (:derived (UnsafePose ?o ?p)
    (exists (?o2 ?p2) (and (Pose ?o ?p) (Pose ?o2 ?p2) (AtPose ?o2 ?p2) (not (= ?o ?o2))
                           (not (CFreePosePose ?o ?p ?o2 ?p2)))))

  ; an arm trajectory (with what it carries or pushes) that sweeps through an object where it is now
  (:derived (UnsafeATraj ?t)
    (exists (?o2 ?p2) (and (ATraj ?t) (Pose ?o2 ?p2) (AtPose ?o2 ?p2)
                           (not (CFreeTrajPose ?t ?o2 ?p2)))))
)
