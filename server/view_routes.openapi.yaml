# The routes of server/view_routes.cpp (issue 4), written for openapi.yaml: paste the
# entries under `paths:` there (they use its components: PlanId, ForestId, NotFound,
# BadRequest, Unprocessable, MethodNotAllowed, Problem). view_route_table() lists the
# same paths, so an openapi test can check them as it checks route_table().
paths:
  /:
    get:
      tags: [dashboard]
      operationId: getDashboard
      summary: The dashboard (one HTML page; its files are under /static/)
      responses:
        "200":
          description: The page.
          content:
            text/html: {schema: {type: string}}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}

  /static/{name}:
    parameters:
      - name: name
        in: path
        required: true
        schema: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"}
    get:
      tags: [dashboard]
      operationId: getStaticFile
      summary: A file of the dashboard (app.js, style.css, favicon.svg), compiled into the server
      responses:
        "200":
          description: The file.
          content:
            text/javascript: {schema: {type: string}}
            text/css: {schema: {type: string}}
            image/svg+xml: {schema: {type: string}}
        "404": {$ref: "#/components/responses/NotFound"}

  /v1/forests/{id}/map.svg:
    parameters:
      - $ref: "#/components/parameters/ForestId"
    get:
      tags: [forests]
      operationId: getForestMap
      summary: The forest alone as an SVG map
      description: |
        Base (square), high points (filled triangles), low points (open circles), each with
        a <title>; a km scale bar; wgs84 forests in a local equirectangular projection,
        north up. The root <svg> carries data-crs, data-x0, data-y0, data-sx, data-sy:
        x = x0 + u / sx and y = y0 - v / sy for a point (u, v) of the viewBox.
      responses:
        "200":
          description: The map.
          content:
            image/svg+xml: {schema: {type: string}}
        "404": {$ref: "#/components/responses/NotFound"}

  /v1/plans/{pid}/route.svg:
    parameters:
      - $ref: "#/components/parameters/PlanId"
    get:
      tags: [plans]
      operationId: getPlanRouteSvg
      summary: The plan's route as an SVG picture
      description: |
        Every sortie a closed path from the base in its round's colour (later sorties of a
        round dashed), an arrowhead on every leg, a legend with km per round and the total,
        a scale bar; the marks and projection of map.svg.
      responses:
        "200":
          description: The picture.
          content:
            image/svg+xml: {schema: {type: string}}
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: The plan has no result yet.
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}

  /v1/plans/{pid}/convergence.svg:
    parameters:
      - $ref: "#/components/parameters/PlanId"
    get:
      tags: [plans]
      operationId: getPlanConvergenceSvg
      summary: Best total km per generation as an SVG chart (also while the plan runs)
      responses:
        "200":
          description: The chart.
          content:
            image/svg+xml: {schema: {type: string}}
        "404": {$ref: "#/components/responses/NotFound"}

  /v1/plans/{pid}/route.kml:
    parameters:
      - $ref: "#/components/parameters/PlanId"
      - $ref: "#/components/parameters/AltitudeM"
    get:
      tags: [plans]
      operationId: getPlanKml
      summary: The plan as KML 2.2 (a Folder per round, a LineString Placemark per sortie)
      responses:
        "200":
          description: The KML document (Content-Disposition attachment).
          content:
            application/vnd.google-earth.kml+xml: {schema: {type: string}}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: The plan has no result yet.
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
        "422": {$ref: "#/components/responses/Unprocessable"}

  /v1/plans/{pid}/sorties/{round}/{sortie}/mission.plan:
    parameters:
      - $ref: "#/components/parameters/PlanId"
      - $ref: "#/components/parameters/Round"
      - $ref: "#/components/parameters/Sortie"
      - $ref: "#/components/parameters/AltitudeM"
    get:
      tags: [plans]
      operationId: getSortieQgcPlan
      summary: One sortie as a QGroundControl plan file (wgs84 forests only)
      description: |
        fileType "Plan", version 1; mission version 2 with firmwareType 12 (PX4),
        vehicleType 2, cruiseSpeed (uav.speed_kmh in m/s when known), hoverSpeed,
        plannedHomePosition [lat, lon, 0] at the base; SimpleItems (frame 3, doJumpId from
        1, 7 params, AltitudeMode 1): TAKEOFF (22), one NAV_WAYPOINT (16) per stop in
        visiting order, RETURN_TO_LAUNCH (20); empty geoFence and rallyPoints.
      responses:
        "200":
          description: The plan file (Content-Disposition attachment).
          content:
            application/vnd.qgroundcontrol.plan+json: {schema: {type: object}}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: The plan has no result yet.
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
        "422":
          description: The forest is planar (x, y in km), or alt_m is out of (0, 1000].
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
              examples:
                planar:
                  value: {"type": "urn:lookout:problem:invalid-fields", "title": "Mission files need a wgs84 forest", "status": 422, "detail": "/crs: A QGroundControl plan needs longitude and latitude, but forest 'case1-s01' is planar (x, y in km); create it with \"crs\": \"wgs84\" to fly it", "errors": [{"pointer": "/crs", "detail": "A QGroundControl plan needs longitude and latitude, but forest 'case1-s01' is planar (x, y in km); create it with \"crs\": \"wgs84\" to fly it"}]}

  /v1/plans/{pid}/sorties/{round}/{sortie}/mission.waypoints:
    parameters:
      - $ref: "#/components/parameters/PlanId"
      - $ref: "#/components/parameters/Round"
      - $ref: "#/components/parameters/Sortie"
      - $ref: "#/components/parameters/AltitudeM"
    get:
      tags: [plans]
      operationId: getSortieWaypoints
      summary: One sortie as a QGC WPL 110 waypoint file (tab-separated, home at index 0)
      responses:
        "200":
          description: The waypoint file (Content-Disposition attachment).
          content:
            text/plain: {schema: {type: string}}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: The plan has no result yet.
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Problem"}
        "422": {$ref: "#/components/responses/Unprocessable"}

# Add under components.parameters:
components:
  parameters:
    Round:
      name: round
      in: path
      required: true
      description: The round, from 1.
      schema: {type: integer, minimum: 1}
    Sortie:
      name: sortie
      in: path
      required: true
      description: The sortie within the round, from 1.
      schema: {type: integer, minimum: 1}
    AltitudeM:
      name: alt_m
      in: query
      required: false
      description: Flight altitude in metres above home (the base station).
      schema: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 60}
