components:
  schemas:
    Box2:
      additionalProperties: false
      description: protobuf message altpilot.v1.Box2 (JSON mapping)
      properties:
        max:
          $ref: "#/components/schemas/Point2"
        min:
          $ref: "#/components/schemas/Point2"
      type: object
    ControlCommand:
      additionalProperties: false
      description: protobuf message altpilot.v1.ControlCommand (JSON mapping)
      properties:
        brake:
          $ref: "#/components/schemas/Number"
        steer:
          $ref: "#/components/schemas/Number"
        throttle:
          $ref: "#/components/schemas/Number"
      type: object
    CreateLandmarkRequest:
      additionalProperties: false
      description: protobuf message altpilot.v1.CreateLandmarkRequest (JSON mapping)
      properties:
        position:
          $ref: "#/components/schemas/LatLon"
        positionMap:
          $ref: "#/components/schemas/Point2"
        requestId:
          type: string
        source:
          $ref: "#/components/schemas/LandmarkSource"
        tag:
          type: string
      type: object
    DeleteLandmarkResponse:
      additionalProperties: false
      description: protobuf message altpilot.v1.DeleteLandmarkResponse (JSON mapping)
      properties:
        revision:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
      type: object
    DetectionEvidence:
      additionalProperties: false
      description: protobuf message altpilot.v1.DetectionEvidence (JSON mapping)
      properties:
        frames:
          format: uint32
          minimum: 0
          type: integer
        position:
          $ref: "#/components/schemas/LatLon"
        similarity:
          $ref: "#/components/schemas/Number"
        tag:
          type: string
      type: object
    Error:
      description: Every error answer; code is the HTTP status, status the gRPC code's name
      properties:
        error:
          properties:
            code:
              type: integer
            message:
              type: string
            status:
              type: string
          required:
            - code
            - status
            - message
          type: object
      required:
        - error
      type: object
    EvidenceBatch:
      additionalProperties: false
      description: protobuf message altpilot.v1.EvidenceBatch (JSON mapping)
      properties:
        detections:
          items:
            $ref: "#/components/schemas/DetectionEvidence"
          type: array
        driveId:
          type: string
        passes:
          items:
            $ref: "#/components/schemas/LandmarkPassEvidence"
          type: array
        sequence:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        time:
          format: date-time
          type: string
        vehicleId:
          type: string
      type: object
    Finding:
      additionalProperties: false
      description: protobuf message altpilot.v1.Finding (JSON mapping)
      properties:
        appliedRevision:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        confidence:
          $ref: "#/components/schemas/Number"
        detections:
          format: uint32
          minimum: 0
          type: integer
        drives:
          format: uint32
          minimum: 0
          type: integer
        id:
          type: string
        kind:
          $ref: "#/components/schemas/FindingKind"
        landmarkId:
          type: string
        passes:
          format: uint32
          minimum: 0
          type: integer
        position:
          $ref: "#/components/schemas/LatLon"
        positionMap:
          $ref: "#/components/schemas/Point2"
        positionSdM:
          $ref: "#/components/schemas/Number"
        proposedPosition:
          $ref: "#/components/schemas/LatLon"
        proposedPositionMap:
          $ref: "#/components/schemas/Point2"
        proposedTag:
          type: string
        resolvedBy:
          type: string
        seen:
          format: uint32
          minimum: 0
          type: integer
        status:
          $ref: "#/components/schemas/FindingStatus"
        tag:
          type: string
      type: object
    FindingKind:
      description: protobuf enum altpilot.v1.FindingKind
      oneOf:
        - enum:
            - FINDING_KIND_UNSPECIFIED
            - LIKELY_MISSING
            - LIKELY_MISPLACED
            - LIKELY_MISLABELED
            - CANDIDATE_NEW
          type: string
        - type: integer
    FindingStatus:
      description: protobuf enum altpilot.v1.FindingStatus
      oneOf:
        - enum:
            - FINDING_STATUS_UNSPECIFIED
            - OPEN
            - ACCEPTED
            - REJECTED
          type: string
        - type: integer
    Goal:
      additionalProperties: false
      description: "protobuf message altpilot.v1.Goal (JSON mapping); target: at most one of xy, latlon"
      properties:
        description:
          type: string
        landmarkId:
          type: string
        latlon:
          $ref: "#/components/schemas/LatLon"
        xy:
          $ref: "#/components/schemas/Point2"
      type: object
    GoalCandidate:
      additionalProperties: false
      description: protobuf message altpilot.v1.GoalCandidate (JSON mapping)
      properties:
        landmark:
          $ref: "#/components/schemas/Landmark"
        offRoadM:
          $ref: "#/components/schemas/Number"
        routeM:
          $ref: "#/components/schemas/Number"
        score:
          $ref: "#/components/schemas/Number"
      type: object
    GoalDropoff:
      additionalProperties: false
      description: protobuf message altpilot.v1.GoalDropoff (JSON mapping)
      properties:
        latlon:
          $ref: "#/components/schemas/LatLon"
        via:
          type: string
        walkM:
          $ref: "#/components/schemas/Number"
        xy:
          $ref: "#/components/schemas/Point2"
      type: object
    GoalRecord:
      additionalProperties: false
      description: protobuf message altpilot.v1.GoalRecord (JSON mapping)
      properties:
        created:
          format: date-time
          type: string
        id:
          type: string
        mission:
          $ref: "#/components/schemas/MissionStatus"
        missionError:
          type: string
        missionId:
          type: string
        request:
          $ref: "#/components/schemas/GoalRequest"
        resolution:
          $ref: "#/components/schemas/GoalResolution"
        state:
          $ref: "#/components/schemas/GoalState"
        vehicleId:
          type: string
      type: object
    GoalRequest:
      additionalProperties: false
      description: protobuf message altpilot.v1.GoalRequest (JSON mapping)
      properties:
        acceptAmbiguous:
          type: boolean
        fromLat:
          $ref: "#/components/schemas/Number"
        fromLon:
          $ref: "#/components/schemas/Number"
        landmarkId:
          type: string
        lat:
          $ref: "#/components/schemas/Number"
        lon:
          $ref: "#/components/schemas/Number"
        options:
          $ref: "#/components/schemas/MissionOptions"
        text:
          type: string
        vehicleId:
          type: string
        x:
          $ref: "#/components/schemas/Number"
        y:
          $ref: "#/components/schemas/Number"
      type: object
    GoalResolution:
      additionalProperties: false
      description: protobuf message altpilot.v1.GoalResolution (JSON mapping)
      properties:
        ambiguous:
          type: boolean
        backend:
          type: string
        candidates:
          items:
            $ref: "#/components/schemas/GoalCandidate"
          type: array
        description:
          type: string
        dropoff:
          $ref: "#/components/schemas/GoalDropoff"
        goalLatlon:
          $ref: "#/components/schemas/LatLon"
        goalOnRoad:
          $ref: "#/components/schemas/Point2"
        goalSnapM:
          $ref: "#/components/schemas/Number"
        goalXy:
          $ref: "#/components/schemas/Point2"
        landmark:
          $ref: "#/components/schemas/GoalCandidate"
        note:
          type: string
        rule:
          type: string
      type: object
    GoalState:
      description: protobuf enum altpilot.v1.GoalState
      oneOf:
        - enum:
            - GOAL_STATE_UNSPECIFIED
            - GOAL_STATE_NEEDS_CHOICE
            - GOAL_STATE_SUBMITTED
          type: string
        - type: integer
    HistorySample:
      additionalProperties: false
      description: protobuf message altpilot.v1.HistorySample (JSON mapping)
      properties:
        distanceM:
          $ref: "#/components/schemas/Number"
        errorM:
          $ref: "#/components/schemas/Number"
        latency:
          $ref: "#/components/schemas/StageLatency"
        spreadM:
          $ref: "#/components/schemas/Number"
        tick:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        timeS:
          $ref: "#/components/schemas/Number"
      type: object
    Landmark:
      additionalProperties: false
      description: protobuf message altpilot.v1.Landmark (JSON mapping)
      properties:
        created:
          format: date-time
          type: string
        id:
          type: string
        osmRef:
          type: string
        position:
          $ref: "#/components/schemas/LatLon"
        positionMap:
          $ref: "#/components/schemas/Point2"
        revision:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        source:
          $ref: "#/components/schemas/LandmarkSource"
        tag:
          type: string
        updated:
          format: date-time
          type: string
      type: object
    LandmarkPassEvidence:
      additionalProperties: false
      description: protobuf message altpilot.v1.LandmarkPassEvidence (JSON mapping)
      properties:
        closestRangeM:
          $ref: "#/components/schemas/Number"
        detectionProbability:
          $ref: "#/components/schemas/Number"
        expectedFrames:
          format: uint32
          minimum: 0
          type: integer
        landmarkId:
          type: string
        matchedFrames:
          format: uint32
          minimum: 0
          type: integer
        offsetEastM:
          $ref: "#/components/schemas/Number"
        offsetNorthM:
          $ref: "#/components/schemas/Number"
        tag:
          type: string
      type: object
    LandmarkQuery:
      additionalProperties: false
      description: protobuf message altpilot.v1.LandmarkQuery (JSON mapping)
      properties:
        feature:
          items:
            $ref: "#/components/schemas/Number"
          type: array
        id:
          type: string
        tag:
          type: string
      type: object
    LandmarkSource:
      description: protobuf enum altpilot.v1.LandmarkSource
      oneOf:
        - enum:
            - LANDMARK_SOURCE_UNSPECIFIED
            - LANDMARK_SOURCE_OSM
            - LANDMARK_SOURCE_USER
            - LANDMARK_SOURCE_FLEET
            - LANDMARK_SOURCE_AUDIT
          type: string
        - type: integer
    LatLon:
      additionalProperties: false
      description: protobuf message altpilot.v1.LatLon (JSON mapping)
      properties:
        lat:
          $ref: "#/components/schemas/Number"
        lon:
          $ref: "#/components/schemas/Number"
      type: object
    LatLonBox:
      additionalProperties: false
      description: protobuf message altpilot.v1.LatLonBox (JSON mapping)
      properties:
        max:
          $ref: "#/components/schemas/LatLon"
        min:
          $ref: "#/components/schemas/LatLon"
      type: object
    ListFindingsResponse:
      additionalProperties: false
      description: protobuf message altpilot.v1.ListFindingsResponse (JSON mapping)
      properties:
        findings:
          items:
            $ref: "#/components/schemas/Finding"
          type: array
      type: object
    ListLandmarksResponse:
      additionalProperties: false
      description: protobuf message altpilot.v1.ListLandmarksResponse (JSON mapping)
      properties:
        landmarks:
          items:
            $ref: "#/components/schemas/Landmark"
          type: array
        truncated:
          type: boolean
      type: object
    ListVehiclesResponse:
      additionalProperties: false
      description: protobuf message altpilot.v1.ListVehiclesResponse (JSON mapping)
      properties:
        vehicles:
          items:
            $ref: "#/components/schemas/Vehicle"
          type: array
      type: object
    LocalizationHealth:
      description: protobuf enum altpilot.v1.LocalizationHealth
      oneOf:
        - enum:
            - LOCALIZATION_HEALTH_UNSPECIFIED
            - LOCALIZING
            - LOCALIZED
            - LOST
          type: string
        - type: integer
    MapFrame:
      additionalProperties: false
      description: protobuf message altpilot.v1.MapFrame (JSON mapping)
      properties:
        northern:
          type: boolean
        origin:
          $ref: "#/components/schemas/LatLon"
        originEastingM:
          $ref: "#/components/schemas/Number"
        originNorthingM:
          $ref: "#/components/schemas/Number"
        utmZone:
          format: int32
          type: integer
      type: object
    MapInfo:
      additionalProperties: false
      description: protobuf message altpilot.v1.MapInfo (JSON mapping)
      properties:
        bbox:
          $ref: "#/components/schemas/LatLonBox"
        bboxMap:
          $ref: "#/components/schemas/Box2"
        buildings:
          format: uint32
          minimum: 0
          type: integer
        edges:
          format: uint32
          minimum: 0
          type: integer
        frame:
          $ref: "#/components/schemas/MapFrame"
        intersections:
          format: uint32
          minimum: 0
          type: integer
        landmarkRevision:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        landmarkTags:
          additionalProperties:
            format: uint32
            minimum: 0
            type: integer
          type: object
        loadMs:
          $ref: "#/components/schemas/Number"
        nodes:
          format: uint32
          minimum: 0
          type: integer
        osmLandmarks:
          format: uint32
          minimum: 0
          type: integer
        path:
          type: string
        roadKm:
          $ref: "#/components/schemas/Number"
        ways:
          format: uint32
          minimum: 0
          type: integer
      type: object
    MissionOptions:
      additionalProperties: false
      description: protobuf message altpilot.v1.MissionOptions (JSON mapping)
      properties:
        arrivalRadiusM:
          $ref: "#/components/schemas/Number"
        creepSpeedMS:
          $ref: "#/components/schemas/Number"
        dtS:
          $ref: "#/components/schemas/Number"
        globalStart:
          type: boolean
        maxSimS:
          $ref: "#/components/schemas/Number"
        method:
          type: string
        particles:
          format: uint32
          minimum: 0
          type: integer
        realtime:
          type: boolean
        reportTruth:
          type: boolean
        seed:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        start:
          $ref: "#/components/schemas/PoseWithCovariance"
        waitWhileLocalizing:
          type: boolean
      type: object
    MissionState:
      description: protobuf enum altpilot.v1.MissionState
      oneOf:
        - enum:
            - MISSION_STATE_UNSPECIFIED
            - MISSION_STATE_IDLE
            - MISSION_STATE_LOCALIZING
            - MISSION_STATE_DRIVING
            - MISSION_STATE_ARRIVED
            - MISSION_STATE_FAILED
            - MISSION_STATE_CANCELLED
          type: string
        - type: integer
    MissionStatus:
      additionalProperties: false
      description: protobuf message altpilot.v1.MissionStatus (JSON mapping)
      properties:
        collisions:
          format: uint32
          minimum: 0
          type: integer
        command:
          $ref: "#/components/schemas/ControlCommand"
        distanceM:
          $ref: "#/components/schemas/Number"
        estimate:
          $ref: "#/components/schemas/PoseEstimate"
        goal:
          $ref: "#/components/schemas/Goal"
        goalOnRoad:
          $ref: "#/components/schemas/Point2"
        hasTruth:
          type: boolean
        latency:
          $ref: "#/components/schemas/StageLatency"
        localizedAfterM:
          $ref: "#/components/schemas/Number"
        missionId:
          type: string
        reason:
          type: string
        remainingM:
          $ref: "#/components/schemas/Number"
        route:
          items:
            $ref: "#/components/schemas/Point2"
          type: array
        routeLengthM:
          $ref: "#/components/schemas/Number"
        routeUnchanged:
          type: boolean
        safeStop:
          type: boolean
        speedMS:
          $ref: "#/components/schemas/Number"
        state:
          $ref: "#/components/schemas/MissionState"
        tick:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        timeS:
          $ref: "#/components/schemas/Number"
        truthDistanceM:
          $ref: "#/components/schemas/Number"
        truthPose:
          $ref: "#/components/schemas/Pose2"
        waypoints:
          items:
            $ref: "#/components/schemas/Point2"
          type: array
      type: object
    MissionSummary:
      additionalProperties: false
      description: protobuf message altpilot.v1.MissionSummary (JSON mapping)
      properties:
        description:
          type: string
        distanceM:
          $ref: "#/components/schemas/Number"
        goalId:
          type: string
        kept:
          type: boolean
        missionId:
          type: string
        samples:
          format: uint32
          minimum: 0
          type: integer
        started:
          format: date-time
          type: string
        state:
          $ref: "#/components/schemas/MissionState"
        timeS:
          $ref: "#/components/schemas/Number"
      type: object
    Number:
      description: "a double or float field: a JSON number, or NaN and the infinities as strings"
      oneOf:
        - type: number
        - enum:
            - NaN
            - Infinity
            - -Infinity
          type: string
    Point2:
      additionalProperties: false
      description: protobuf message altpilot.v1.Point2 (JSON mapping)
      properties:
        x:
          $ref: "#/components/schemas/Number"
        y:
          $ref: "#/components/schemas/Number"
      type: object
    Pose2:
      additionalProperties: false
      description: protobuf message altpilot.v1.Pose2 (JSON mapping)
      properties:
        theta:
          $ref: "#/components/schemas/Number"
        x:
          $ref: "#/components/schemas/Number"
        y:
          $ref: "#/components/schemas/Number"
      type: object
    PoseEstimate:
      additionalProperties: false
      description: protobuf message altpilot.v1.PoseEstimate (JSON mapping)
      properties:
        ess:
          $ref: "#/components/schemas/Number"
        groundSamples:
          format: uint32
          minimum: 0
          type: integer
        headingSdRad:
          $ref: "#/components/schemas/Number"
        health:
          $ref: "#/components/schemas/LocalizationHealth"
        landmarkEvidence:
          $ref: "#/components/schemas/EvidenceBatch"
        landmarkQueries:
          items:
            $ref: "#/components/schemas/LandmarkQuery"
          type: array
        landmarkRevision:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
        landmarks:
          format: uint32
          minimum: 0
          type: integer
        medianPosition:
          $ref: "#/components/schemas/Point2"
        method:
          type: string
        motionOnly:
          type: boolean
        odometryScale:
          $ref: "#/components/schemas/Number"
        particleCount:
          format: uint32
          minimum: 0
          type: integer
        particles:
          items:
            $ref: "#/components/schemas/WeightedPose"
          type: array
        pose:
          $ref: "#/components/schemas/PoseWithCovariance"
        positionVarianceM2:
          $ref: "#/components/schemas/Number"
        recovering:
          type: boolean
        sessionId:
          type: string
        standing:
          type: boolean
        timeS:
          $ref: "#/components/schemas/Number"
        unknownMatches:
          format: uint32
          minimum: 0
          type: integer
        updateMs:
          $ref: "#/components/schemas/Number"
        updates:
          format: uint64
          pattern: ^[0-9]+$
          type:
            - string
            - integer
      type: object
    PoseWithCovariance:
      additionalProperties: false
      description: protobuf message altpilot.v1.PoseWithCovariance (JSON mapping)
      properties:
        covariance:
          items:
            $ref: "#/components/schemas/Number"
          type: array
        pose:
          $ref: "#/components/schemas/Pose2"
      type: object
    RoadEdge:
      additionalProperties: false
      description: protobuf message altpilot.v1.RoadEdge (JSON mapping)
      properties:
        backward:
          type: boolean
        forward:
          type: boolean
        fromNode:
          format: uint32
          minimum: 0
          type: integer
        highway:
          type: string
        id:
          format: uint32
          minimum: 0
          type: integer
        lengthM:
          $ref: "#/components/schemas/Number"
        name:
          type: string
        osmWayId:
          format: int64
          pattern: ^-?[0-9]+$
          type:
            - string
            - integer
        polyline:
          items:
            $ref: "#/components/schemas/Point2"
          type: array
        toNode:
          format: uint32
          minimum: 0
          type: integer
        widthM:
          $ref: "#/components/schemas/Number"
      type: object
    RoadNetwork:
      additionalProperties: false
      description: protobuf message altpilot.v1.RoadNetwork (JSON mapping)
      properties:
        edges:
          items:
            $ref: "#/components/schemas/RoadEdge"
          type: array
        nodes:
          items:
            $ref: "#/components/schemas/RoadNode"
          type: array
      type: object
    RoadNode:
      additionalProperties: false
      description: protobuf message altpilot.v1.RoadNode (JSON mapping)
      properties:
        degree:
          format: uint32
          minimum: 0
          type: integer
        id:
          format: uint32
          minimum: 0
          type: integer
        osmNodeId:
          format: int64
          pattern: ^-?[0-9]+$
          type:
            - string
            - integer
        position:
          $ref: "#/components/schemas/Point2"
      type: object
    ScoredLandmark:
      additionalProperties: false
      description: protobuf message altpilot.v1.ScoredLandmark (JSON mapping)
      properties:
        landmark:
          $ref: "#/components/schemas/Landmark"
        score:
          $ref: "#/components/schemas/Number"
      type: object
    SearchLandmarksResponse:
      additionalProperties: false
      description: protobuf message altpilot.v1.SearchLandmarksResponse (JSON mapping)
      properties:
        encoder:
          type: string
        results:
          items:
            $ref: "#/components/schemas/ScoredLandmark"
          type: array
      type: object
    StageLatency:
      additionalProperties: false
      description: protobuf message altpilot.v1.StageLatency (JSON mapping)
      properties:
        localizationMs:
          $ref: "#/components/schemas/Number"
        perceptionMs:
          $ref: "#/components/schemas/Number"
        plannerMs:
          $ref: "#/components/schemas/Number"
        tickMs:
          $ref: "#/components/schemas/Number"
        vehicleMs:
          $ref: "#/components/schemas/Number"
      type: object
    StateChange:
      additionalProperties: false
      description: protobuf message altpilot.v1.StateChange (JSON mapping)
      properties:
        distanceM:
          $ref: "#/components/schemas/Number"
        reason:
          type: string
        state:
          $ref: "#/components/schemas/MissionState"
        timeS:
          $ref: "#/components/schemas/Number"
      type: object
    UpdateLandmarkRequest:
      additionalProperties: false
      description: protobuf message altpilot.v1.UpdateLandmarkRequest (JSON mapping)
      properties:
        id:
          type: string
        position:
          $ref: "#/components/schemas/LatLon"
        positionMap:
          $ref: "#/components/schemas/Point2"
        tag:
          type: string
        updateMask:
          items:
            type: string
          type: array
      type: object
    Vehicle:
      additionalProperties: false
      description: protobuf message altpilot.v1.Vehicle (JSON mapping)
      properties:
        id:
          type: string
      type: object
    VehicleHistory:
      additionalProperties: false
      description: protobuf message altpilot.v1.VehicleHistory (JSON mapping)
      properties:
        missionId:
          type: string
        missions:
          items:
            $ref: "#/components/schemas/MissionSummary"
          type: array
        samples:
          items:
            $ref: "#/components/schemas/HistorySample"
          type: array
        state:
          $ref: "#/components/schemas/MissionState"
        states:
          items:
            $ref: "#/components/schemas/StateChange"
          type: array
        track:
          items:
            $ref: "#/components/schemas/Point2"
          type: array
        truthTrack:
          items:
            $ref: "#/components/schemas/Point2"
          type: array
        vehicleId:
          type: string
      type: object
    WeightedPose:
      additionalProperties: false
      description: protobuf message altpilot.v1.WeightedPose (JSON mapping)
      properties:
        theta:
          $ref: "#/components/schemas/Number"
        weight:
          $ref: "#/components/schemas/Number"
        x:
          $ref: "#/components/schemas/Number"
        y:
          $ref: "#/components/schemas/Number"
      type: object
  securitySchemes:
    bearer:
      description: A token of auth.tokens_file (role rider or operator)
      scheme: bearer
      type: http
info:
  description: "Riders send goals in words or points, operators annotate the map, dashboards watch vehicles. Bodies are protobuf's JSON mapping of the altpilot.v1 GoalService messages (proto/altpilot/v1/goal.proto): lowerCamelCase names (snake_case accepted on input), unknown fields are errors, 64-bit integers are strings, enums are names. Every call but health and this document carries Authorization: Bearer TOKEN; a route's x-altpilot-role says which role it needs (operator tokens may do what riders may)."
  title: altpilot goal gateway REST API
  version: v1
openapi: "3.1.0"
paths:
  /v1/findings:
    get:
      operationId: listFindings
      parameters:
        - description: min_lat,min_lon,max_lat,max_lon (degrees)
          in: query
          name: bbox
          required: false
          schema:
            pattern: ^[-0-9.eE+]+(,[-0-9.eE+]+){3}$
            type: string
        - description: comma list of likely_missing, likely_misplaced, likely_mislabeled, candidate_new
          in: query
          name: kinds
          required: false
          schema:
            type: string
        - description: also accepted and rejected findings
          in: query
          name: include_resolved
          required: false
          schema:
            type: boolean
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ListFindingsResponse"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "403":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The token's role may not do this (PERMISSION_DENIED)
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: "What the fleet's drives say about the landmarks (the landmark audit): likely missing, misplaced, mislabeled landmarks and candidate new ones, with their evidence and confidence; open ones unless include_resolved"
      tags:
        - altpilot
      x-altpilot-role: operator
  /v1/findings/{id}:accept:
    post:
      operationId: acceptFinding
      parameters:
        - description: the finding's id
          in: path
          name: id
          required: true
          schema:
            pattern: ^[A-Za-z0-9_\-:#/.]{1,200}$
            type: string
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Finding"
          description: OK
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "403":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The token's role may not do this (PERMISSION_DENIED)
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "409":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not possible now (FAILED_PRECONDITION): a mission is running, no map is loaded, a retry of a deleted landmark's create, a finding decided already"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: Apply a finding to the landmark store (source audit, recorded under the operator's name); every car gets the change through the landmark stream
      tags:
        - altpilot
      x-altpilot-role: operator
  /v1/findings/{id}:reject:
    post:
      operationId: rejectFinding
      parameters:
        - description: the finding's id
          in: path
          name: id
          required: true
          schema:
            pattern: ^[A-Za-z0-9_\-:#/.]{1,200}$
            type: string
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Finding"
          description: OK
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "403":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The token's role may not do this (PERMISSION_DENIED)
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "409":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not possible now (FAILED_PRECONDITION): a mission is running, no map is loaded, a retry of a deleted landmark's create, a finding decided already"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: Record that a finding is wrong (nothing changes)
      tags:
        - altpilot
      x-altpilot-role: operator
  /v1/goals:
    post:
      operationId: submitGoal
      requestBody:
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/GoalRequest"
        required: true
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/GoalRecord"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "403":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The token's role may not do this (PERMISSION_DENIED)
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "409":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not possible now (FAILED_PRECONDITION): a mission is running, no map is loaded, a retry of a deleted landmark's create, a finding decided already"
        "413":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body is larger than rest.max_body_bytes (decided from Content-Length)
        "415":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body's media type is not application/json
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
        "504":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway answered too late (DEADLINE_EXCEEDED)
      summary: Resolve a request to a place and start the mission on the vehicle (a record is stored before the answer); an ambiguous resolution starts nothing (GOAL_STATE_NEEDS_CHOICE) unless acceptAmbiguous
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/goals/{id}:
    get:
      operationId: getGoal
      parameters:
        - description: the goal's id
          in: path
          name: id
          required: true
          schema:
            pattern: ^[A-Za-z0-9_\-]{1,64}$
            type: string
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/GoalRecord"
          description: OK
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: A stored goal with its mission's live status
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/goals:resolve:
    post:
      operationId: resolveGoal
      requestBody:
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/GoalRequest"
        required: true
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/GoalResolution"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "413":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body is larger than rest.max_body_bytes (decided from Content-Length)
        "415":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body's media type is not application/json
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
        "504":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway answered too late (DEADLINE_EXCEEDED)
      summary: Resolve a request to a place without starting a mission
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/healthz:
    get:
      operationId: health
      responses:
        "200":
          content:
            application/json:
              schema:
                properties:
                  status:
                    enum:
                      - SERVING
                    type: string
                required:
                  - status
                type: object
          description: Serving
      security:
        []
      summary: Whether the gateway serves
      tags:
        - altpilot
      x-altpilot-role: none
  /v1/landmarks:
    get:
      operationId: listLandmarks
      parameters:
        - description: min_lat,min_lon,max_lat,max_lon (degrees)
          in: query
          name: bbox
          required: false
          schema:
            pattern: ^[-0-9.eE+]+(,[-0-9.eE+]+){3}$
            type: string
        - description: "at most this many (0: the server's cap)"
          in: query
          name: limit
          required: false
          schema:
            minimum: 0
            type: integer
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ListLandmarksResponse"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: Landmarks, optionally inside a box
      tags:
        - altpilot
      x-altpilot-role: rider
    post:
      operationId: createLandmark
      requestBody:
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/CreateLandmarkRequest"
        required: true
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Landmark"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "403":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The token's role may not do this (PERMISSION_DENIED)
        "409":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not possible now (FAILED_PRECONDITION): a mission is running, no map is loaded, a retry of a deleted landmark's create, a finding decided already"
        "413":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body is larger than rest.max_body_bytes (decided from Content-Length)
        "415":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body's media type is not application/json
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: Add a landmark (with requestId, a retry after a lost answer returns the first landmark; after the landmark was deleted, 409)
      tags:
        - altpilot
      x-altpilot-role: operator
  /v1/landmarks/{id}:
    delete:
      operationId: deleteLandmark
      parameters:
        - description: the landmark's id
          in: path
          name: id
          required: true
          schema:
            pattern: ^[A-Za-z0-9_\-/]{1,80}$
            type: string
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/DeleteLandmarkResponse"
          description: OK
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "403":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The token's role may not do this (PERMISSION_DENIED)
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: Remove a landmark
      tags:
        - altpilot
      x-altpilot-role: operator
    patch:
      operationId: updateLandmark
      parameters:
        - description: the landmark's id
          in: path
          name: id
          required: true
          schema:
            pattern: ^[A-Za-z0-9_\-/]{1,80}$
            type: string
      requestBody:
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/UpdateLandmarkRequest"
        required: true
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Landmark"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "403":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The token's role may not do this (PERMISSION_DENIED)
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "413":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body is larger than rest.max_body_bytes (decided from Content-Length)
        "415":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: The body's media type is not application/json
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: Change a landmark's tag or position (updateMask)
      tags:
        - altpilot
      x-altpilot-role: operator
  /v1/landmarks:search:
    get:
      operationId: searchLandmarks
      parameters:
        - description: what to look for ("somewhere to sit")
          in: query
          name: q
          required: true
          schema:
            minLength: 1
            type: string
        - description: how many (default 10)
          in: query
          name: k
          required: false
          schema:
            minimum: 1
            type: integer
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/SearchLandmarksResponse"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: Landmarks whose tags mean what the text says, best first
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/map:
    get:
      operationId: getMapInfo
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/MapInfo"
          description: OK
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "409":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not possible now (FAILED_PRECONDITION): a mission is running, no map is loaded, a retry of a deleted landmark's create, a finding decided already"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: "The loaded map: extent, projection, road and landmark counts"
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/map/roads:
    get:
      operationId: getRoads
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/RoadNetwork"
          description: OK
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "409":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not possible now (FAILED_PRECONDITION): a mission is running, no map is loaded, a retry of a deleted landmark's create, a finding decided already"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: The road network in the map frame (polylines)
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/openapi.json:
    get:
      operationId: openapi
      responses:
        "200":
          content:
            application/json:
              schema:
                type: object
          description: This document
      security:
        []
      summary: This document
      tags:
        - altpilot
      x-altpilot-role: none
  /v1/vehicles:
    get:
      operationId: listVehicles
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ListVehiclesResponse"
          description: OK
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: The vehicles the gateway knows, with their latest status
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/vehicles/{id}/events:
    get:
      operationId: watchVehicle
      parameters:
        - description: the vehicle's id
          in: path
          name: id
          required: true
          schema:
            pattern: ^[A-Za-z0-9_\-]{1,64}$
            type: string
        - description: the bearer token, for EventSource
          in: query
          name: access_token
          required: false
          schema:
            type: string
      responses:
        "200":
          content:
            text/event-stream:
              schema:
                type: string
          description: An event stream; each `data:` line is a MissionStatus (#/components/schemas/MissionStatus)
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: "Server-sent events of one vehicle: `event: status` with `data:` a MissionStatus (JSON), the latest only; `: ping` every 10 s. EventSource sends no headers: the token may be given as access_token"
      tags:
        - altpilot
      x-altpilot-role: rider
  /v1/vehicles/{id}/history:
    get:
      operationId: getVehicleHistory
      parameters:
        - description: the vehicle's id
          in: path
          name: id
          required: true
          schema:
            pattern: ^[A-Za-z0-9_\-]{1,64}$
            type: string
        - description: "a mission of `missions` (default: the current one)"
          in: query
          name: mission
          required: false
          schema:
            pattern: ^[A-Za-z0-9_\-]{0,64}$
            type: string
      responses:
        "200":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/VehicleHistory"
          description: OK
        "400":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Invalid argument (INVALID_ARGUMENT): the message says which field and why"
        "401":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer"
        "404":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text"
        "429":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)
        "503":
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Error"
          description: A service behind the gateway does not answer (UNAVAILABLE)
      summary: "What the gateway kept of the vehicle's current (or a recent) mission: the track so far, the spread / error / latency samples and the state changes, bounded per mission, with the list of recent missions"
      tags:
        - altpilot
      x-altpilot-role: rider
security:
  - bearer:
      []
servers:
  - description: the gateway that serves this document
    url: /
