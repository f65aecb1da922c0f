/* SPDX-License-Identifier: Apache-2.0 */
/* Test fake of the DJI PSDK flight-controller API that FlyCo's adapter calls (signatures and
 * enum values as documented for PSDK 3.x). */
#ifndef FLYCO_FAKE_DJI_FLIGHT_CONTROLLER_H
#define FLYCO_FAKE_DJI_FLIGHT_CONTROLLER_H
#include "dji_typedef.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  DJI_FLIGHT_CONTROLLER_HORIZONTAL_ANGLE_CONTROL_MODE = 0,
  DJI_FLIGHT_CONTROLLER_HORIZONTAL_VELOCITY_CONTROL_MODE = 1,
  DJI_FLIGHT_CONTROLLER_HORIZONTAL_POSITION_CONTROL_MODE = 2,
  DJI_FLIGHT_CONTROLLER_HORIZONTAL_ANGULAR_RATE_CONTROL_MODE = 3,
} E_DjiFlightControllerHorizontalControlMode;

typedef enum {
  DJI_FLIGHT_CONTROLLER_VERTICAL_VELOCITY_CONTROL_MODE = 0,
  DJI_FLIGHT_CONTROLLER_VERTICAL_POSITION_CONTROL_MODE = 1,
  DJI_FLIGHT_CONTROLLER_VERTICAL_THRUST_CONTROL_MODE = 2,
} E_DjiFlightControllerVerticalControlMode;

typedef enum {
  DJI_FLIGHT_CONTROLLER_YAW_ANGLE_CONTROL_MODE = 0,
  DJI_FLIGHT_CONTROLLER_YAW_ANGLE_RATE_CONTROL_MODE = 1,
} E_DjiFlightControllerYawControlMode;

typedef enum {
  DJI_FLIGHT_CONTROLLER_HORIZONTAL_GROUND_COORDINATE = 0,
  DJI_FLIGHT_CONTROLLER_HORIZONTAL_BODY_COORDINATE = 1,
} E_DjiFlightControllerHorizontalCoordinate;

typedef enum {
  DJI_FLIGHT_CONTROLLER_STABLE_CONTROL_MODE_DISABLE = 0,
  DJI_FLIGHT_CONTROLLER_STABLE_CONTROL_MODE_ENABLE = 1,
} E_DjiFlightControllerStableControlMode;

typedef struct {
  E_DjiFlightControllerHorizontalControlMode horizontalControlMode;
  E_DjiFlightControllerVerticalControlMode verticalControlMode;
  E_DjiFlightControllerYawControlMode yawControlMode;
  E_DjiFlightControllerHorizontalCoordinate horizontalCoordinate;
  E_DjiFlightControllerStableControlMode stableControlMode;
} T_DjiFlightControllerJoystickMode;

#pragma pack(1)
typedef struct {
  float x;   /* ground frame: north, m/s in velocity mode */
  float y;   /* east */
  float z;   /* up positive */
  float yaw; /* deg/s in rate mode */
} T_DjiFlightControllerJoystickCommand;
#pragma pack()

typedef struct {
  double latitude;
  double longitude;
  uint16_t altitude;
} T_DjiFlightControllerRidInfo;

T_DjiReturnCode DjiFlightController_Init(T_DjiFlightControllerRidInfo ridInfo);
T_DjiReturnCode DjiFlightController_DeInit(void);
T_DjiReturnCode DjiFlightController_ObtainJoystickCtrlAuthority(void);
T_DjiReturnCode DjiFlightController_ReleaseJoystickCtrlAuthority(void);
void DjiFlightController_SetJoystickMode(T_DjiFlightControllerJoystickMode joystickMode);
T_DjiReturnCode DjiFlightController_ExecuteJoystickAction(T_DjiFlightControllerJoystickCommand joystickCommand);
T_DjiReturnCode DjiFlightController_StartTakeoff(void);
T_DjiReturnCode DjiFlightController_StartLanding(void);
T_DjiReturnCode DjiFlightController_ExecuteEmergencyBrakeAction(void);
T_DjiReturnCode DjiFlightController_CancelEmergencyBrakeAction(void);

#ifdef __cplusplus
}
#endif
#endif
