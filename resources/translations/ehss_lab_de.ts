<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de">
<context>
    <name>QObject</name>
    <message>
        <source>unit: %1</source>
        <translation>Einheit: %1</translation>
    </message>
    <message>
        <source>range: %1</source>
        <translation>Bereich: %1</translation>
    </message>
    <message>
        <source>shown in %1</source>
        <translation>angezeigt in %1</translation>
    </message>
    <message>
        <source>%1 is structural: it is read when a run starts and cannot change during the run; stop the run to change it</source>
        <translation>%1 ist strukturell: wird beim Start eines Laufs gelesen und kann sich während des Laufs nicht ändern; zum Ändern den Lauf beenden</translation>
    </message>
</context>
<context>
    <name>TwinCause</name>
    <message>
        <source>a steady offset on p1 alone: p1 transmitter drift</source>
        <translation>ein stetiger Versatz nur auf p1: Drift des p1-Druckaufnehmers</translation>
    </message>
    <message>
        <source>a steady offset on p2 alone: p2 transmitter drift</source>
        <translation>ein stetiger Versatz nur auf p2: Drift des p2-Druckaufnehmers</translation>
    </message>
    <message>
        <source>a steady offset on ps alone: ps transmitter drift</source>
        <translation>ein stetiger Versatz nur auf ps: Drift des ps-Druckaufnehmers</translation>
    </message>
    <message>
        <source>supply pressure below the twin at the same command: pump or PRV fault</source>
        <translation>Versorgungsdruck unter dem des Zwillings bei gleichem Befehl: Fehler an Pumpe oder DBV</translation>
    </message>
    <message>
        <source>p1 and p2 both below the twin: external leakage up or a pressure loss</source>
        <translation>p1 und p2 beide unter dem Zwilling: äußere Leckage gestiegen oder ein Druckverlust</translation>
    </message>
    <message>
        <source>supply pressure differs from the twin: pump, PRV or ps transmitter</source>
        <translation>Versorgungsdruck weicht vom Zwilling ab: Pumpe, DBV oder ps-Aufnehmer</translation>
    </message>
    <message>
        <source>chamber pressure differs from the twin: load, leakage or transmitter</source>
        <translation>Kammerdruck weicht vom Zwilling ab: Last, Leckage oder Aufnehmer</translation>
    </message>
    <message>
        <source>a steady offset on x alone: position transmitter drift (or a velocity transmitter offset)</source>
        <translation>gleichbleibender Versatz nur auf x: Drift des Wegaufnehmers (oder ein Versatz des Geschwindigkeitsaufnehmers)</translation>
    </message>
    <message>
        <source>p1 and p2 closer to each other than the twin: internal leakage up or valve flow gain down (worn spool)</source>
        <translation>p1 und p2 näher beieinander als beim Zwilling: innere Leckage gestiegen oder Durchflussverstärkung des Ventils gesunken (verschlissener Schieber)</translation>
    </message>
    <message>
        <source>p1 and p2 pushed apart or both up against the twin: a load force the twin does not have</source>
        <translation>p1 und p2 auseinandergedrückt oder beide über dem Zwilling: eine Lastkraft, die der Zwilling nicht hat</translation>
    </message>
    <message>
        <source>motion differs from the twin with the chamber pressures as the twin&apos;s: friction or a load force</source>
        <translation>Bewegung weicht vom Zwilling ab, die Kammerdrücke wie beim Zwilling: Reibung oder eine Lastkraft</translation>
    </message>
</context>
<context>
    <name>ehss::core</name>
    <message>
        <source>start</source>
        <translation>Start</translation>
    </message>
    <message>
        <source>connecting</source>
        <translation>Verbindungsaufbau</translation>
    </message>
    <message>
        <source>approach</source>
        <translation>Anfahrt</translation>
    </message>
    <message>
        <source>running</source>
        <translation>läuft</translation>
    </message>
    <message>
        <source>pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>resume</source>
        <translation>Fortsetzen</translation>
    </message>
    <message>
        <source>trip</source>
        <translation>Abschaltung</translation>
    </message>
    <message>
        <source>fault</source>
        <translation>Fehler</translation>
    </message>
    <message>
        <source>estop</source>
        <translation>Not-Halt</translation>
    </message>
    <message>
        <source>rearm</source>
        <translation>Entriegeln</translation>
    </message>
    <message>
        <source>stop</source>
        <translation>Stopp</translation>
    </message>
    <message>
        <source>finish</source>
        <translation>Ende</translation>
    </message>
    <message>
        <source>failure</source>
        <translation>Ausfall</translation>
    </message>
    <message>
        <source>refused</source>
        <translation>abgelehnt</translation>
    </message>
    <message>
        <source>activated</source>
        <translation>aktiviert</translation>
    </message>
    <message>
        <source>activation failed</source>
        <translation>Aktivierung fehlgeschlagen</translation>
    </message>
    <message>
        <source>approach done</source>
        <translation>Anfahrt beendet</translation>
    </message>
    <message>
        <source>emergency stop</source>
        <translation>Not-Halt</translation>
    </message>
    <message>
        <source>re-arm</source>
        <translation>Entriegeln</translation>
    </message>
    <message>
        <source>ended</source>
        <translation>beendet</translation>
    </message>
    <message>
        <source>failed</source>
        <translation>fehlgeschlagen</translation>
    </message>
    <message>
        <source>idle</source>
        <translation>bereit</translation>
    </message>
    <message>
        <source>approaching</source>
        <translation>Anfahrt</translation>
    </message>
    <message>
        <source>paused</source>
        <translation>angehalten</translation>
    </message>
    <message>
        <source>holding</source>
        <translation>haltend</translation>
    </message>
    <message>
        <source>tripped</source>
        <translation>abgeschaltet</translation>
    </message>
    <message>
        <source>finished (complete)</source>
        <translation>beendet (vollständig)</translation>
    </message>
    <message>
        <source>finished (incomplete)</source>
        <translation>beendet (unvollständig)</translation>
    </message>
    <message>
        <source>t = %1 s (approach)</source>
        <translation>t = %1 s (Anfahrt)</translation>
    </message>
    <message>
        <source>t = %1 s</source>
        <translation>t = %1 s</translation>
    </message>
    <message>
        <source>%1 refused: %2</source>
        <translation>%1 abgelehnt: %2</translation>
    </message>
    <message>
        <source>no run in progress</source>
        <translation>kein Lauf aktiv</translation>
    </message>
    <message>
        <source>the run tripped (%1): it has ended; Stop or Re-arm ends it, then start a new run</source>
        <translation>der Lauf wurde abgeschaltet (%1): er ist zu Ende; Stopp oder Entriegeln schließt ihn ab, dann einen neuen Lauf starten</translation>
    </message>
    <message>
        <source>a run is already %1</source>
        <translation>ein Lauf ist bereits aktiv (%1)</translation>
    </message>
    <message>
        <source>a trip is latched (%1): re-arm before starting</source>
        <translation>eine Abschaltung ist verriegelt (%1): vor dem Start entriegeln</translation>
    </message>
    <message>
        <source>not connecting</source>
        <translation>kein Verbindungsaufbau</translation>
    </message>
    <message>
        <source>not approaching</source>
        <translation>keine Anfahrt</translation>
    </message>
    <message>
        <source>already paused</source>
        <translation>bereits angehalten</translation>
    </message>
    <message>
        <source>connecting to the rig: nothing to pause yet</source>
        <translation>Verbindung zum Prüfstand wird aufgebaut: noch nichts anzuhalten</translation>
    </message>
    <message>
        <source>not paused</source>
        <translation>nicht angehalten</translation>
    </message>
    <message>
        <source>connecting to the rig: nothing to resume</source>
        <translation>Verbindung zum Prüfstand wird aufgebaut: nichts fortzusetzen</translation>
    </message>
    <message>
        <source>no trip in state %1</source>
        <translation>keine Abschaltung im Zustand %1</translation>
    </message>
    <message>
        <source>faults are reported while tripped</source>
        <translation>Fehler werden im abgeschalteten Zustand gemeldet</translation>
    </message>
    <message>
        <source>connecting to the rig: re-arm once the connection is made (it ends tripped)</source>
        <translation>Verbindung zum Prüfstand wird aufgebaut: entriegeln, sobald die Verbindung steht (sie endet abgeschaltet)</translation>
    </message>
    <message>
        <source>nothing to re-arm: no trip is latched</source>
        <translation>nichts zu entriegeln: keine Abschaltung verriegelt</translation>
    </message>
    <message>
        <source>the loop is not running</source>
        <translation>der Regelkreis läuft nicht</translation>
    </message>
    <message>
        <source>unknown input</source>
        <translation>unbekannte Eingabe</translation>
    </message>
    <message>
        <source>run started</source>
        <translation>Lauf gestartet</translation>
    </message>
    <message>
        <source>connecting to the rig</source>
        <translation>Verbindung zum Prüfstand wird aufgebaut</translation>
    </message>
    <message>
        <source>emergency stop pressed while connecting</source>
        <translation>Not-Halt während des Verbindungsaufbaus gedrückt</translation>
    </message>
    <message>
        <source>emergency stop pressed while connecting: the rig is held at the safe output; no control command was sent</source>
        <translation>Not-Halt während des Verbindungsaufbaus gedrückt: der Prüfstand wird im sicheren Zustand gehalten; kein Stellbefehl wurde gesendet</translation>
    </message>
    <message>
        <source>stopped by the operator while connecting</source>
        <translation>vom Bediener während des Verbindungsaufbaus gestoppt</translation>
    </message>
    <message>
        <source>stopped by the operator while connecting: no control command was sent</source>
        <translation>vom Bediener während des Verbindungsaufbaus gestoppt: kein Stellbefehl wurde gesendet</translation>
    </message>
    <message>
        <source>approach to x_d(0)</source>
        <translation>Anfahrt nach x_d(0)</translation>
    </message>
    <message>
        <source>the experiment clock starts</source>
        <translation>die Versuchsuhr startet</translation>
    </message>
    <message>
        <source>at x_d(0): the experiment clock starts</source>
        <translation>bei x_d(0): die Versuchsuhr startet</translation>
    </message>
    <message>
        <source>connect failed: %1</source>
        <translation>Verbindung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>connect failed: %1; the emergency stop stays latched: re-arm before starting</source>
        <translation>Verbindung fehlgeschlagen: %1; der Not-Halt bleibt verriegelt: vor dem Start entriegeln</translation>
    </message>
    <message>
        <source>paused: the loop holds the actuator where the reference stopped</source>
        <translation>angehalten: der Regelkreis hält den Zylinder dort, wo die Führungsgröße stehen blieb</translation>
    </message>
    <message>
        <source>resumed the approach to x_d(0)</source>
        <translation>Anfahrt nach x_d(0) fortgesetzt</translation>
    </message>
    <message>
        <source>resumed</source>
        <translation>fortgesetzt</translation>
    </message>
    <message>
        <source>safety trip: %1; the run has ended, the output is held safe</source>
        <translation>Sicherheitsabschaltung: %1; der Lauf ist zu Ende, die Ausgänge bleiben sicher</translation>
    </message>
    <message>
        <source>%1 (while tripped)</source>
        <translation>%1 (im abgeschalteten Zustand)</translation>
    </message>
    <message>
        <source>emergency stop while connecting: latched; once connected the rig is held at the safe output and no control command is sent</source>
        <translation>Not-Halt während des Verbindungsaufbaus: verriegelt; nach dem Verbinden wird der Prüfstand im sicheren Zustand gehalten und kein Stellbefehl gesendet</translation>
    </message>
    <message>
        <source>EMERGENCY STOP: the safe output is forced; the run has ended</source>
        <translation>NOT-HALT: die Ausgänge sind sicher geschaltet; der Lauf ist zu Ende</translation>
    </message>
    <message>
        <source>emergency stop: already tripped, the output is safe</source>
        <translation>Not-Halt: bereits abgeschaltet, die Ausgänge sind sicher</translation>
    </message>
    <message>
        <source>emergency stop latched with no run in progress: re-arm before the next start</source>
        <translation>Not-Halt ohne aktiven Lauf verriegelt: vor dem nächsten Start entriegeln</translation>
    </message>
    <message>
        <source>trip acknowledged (%1): the run ends incomplete at %2; start a new run when ready</source>
        <translation>Abschaltung quittiert (%1): der Lauf endet unvollständig bei %2; einen neuen Lauf starten, wenn bereit</translation>
    </message>
    <message>
        <source>trip acknowledged (%1): ready for a new run</source>
        <translation>Abschaltung quittiert (%1): bereit für einen neuen Lauf</translation>
    </message>
    <message>
        <source>stop requested while connecting: the run ends once the connection is made</source>
        <translation>Stopp während des Verbindungsaufbaus angefordert: der Lauf endet, sobald die Verbindung steht</translation>
    </message>
    <message>
        <source>stopped after the trip (%1); the trip stays latched until re-armed</source>
        <translation>nach der Abschaltung gestoppt (%1); die Abschaltung bleibt bis zum Entriegeln verriegelt</translation>
    </message>
    <message>
        <source>stopped by the operator; the run ends incomplete at %1</source>
        <translation>vom Bediener gestoppt; der Lauf endet unvollständig bei %1</translation>
    </message>
    <message>
        <source>stopped by the operator at %1</source>
        <translation>vom Bediener gestoppt bei %1</translation>
    </message>
    <message>
        <source>the loop ended after the trip (%1)</source>
        <translation>der Regelkreis endete nach der Abschaltung (%1)</translation>
    </message>
    <message>
        <source>ended during the approach</source>
        <translation>während der Anfahrt beendet</translation>
    </message>
    <message>
        <source>ended during the approach: the experiment never started</source>
        <translation>während der Anfahrt beendet: der Versuch hat nie begonnen</translation>
    </message>
    <message>
        <source>finished: the whole experiment ran (%1)</source>
        <translation>beendet: der ganze Versuch ist gelaufen (%1)</translation>
    </message>
    <message>
        <source>the run failed at %1: %2</source>
        <translation>der Lauf ist bei %1 fehlgeschlagen: %2</translation>
    </message>
    <message>
        <source>tripped: %1</source>
        <translation>abgeschaltet: %1</translation>
    </message>
    <message>
        <source>failed: %1</source>
        <translation>fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>communication loss</source>
        <translation>Kommunikationsverlust</translation>
    </message>
    <message>
        <source>device fault</source>
        <translation>Gerätefehler</translation>
    </message>
    <message>
        <source>backend fault</source>
        <translation>Backend-Fehler</translation>
    </message>
    <message>
        <source>sensor not a number</source>
        <translation>Sensorwert keine Zahl</translation>
    </message>
    <message>
        <source>sensor out of range</source>
        <translation>Sensor außerhalb des Messbereichs</translation>
    </message>
    <message>
        <source>sensors frozen</source>
        <translation>Sensoren eingefroren</translation>
    </message>
    <message>
        <source>position soft limit</source>
        <translation>Software-Endlage der Position</translation>
    </message>
    <message>
        <source>pressure limit</source>
        <translation>Druckgrenze</translation>
    </message>
    <message>
        <source>valve command rate</source>
        <translation>Ventilstellrate</translation>
    </message>
    <message>
        <source>command not a number</source>
        <translation>Stellbefehl keine Zahl</translation>
    </message>
    <message>
        <source>following error</source>
        <translation>Schleppfehler</translation>
    </message>
    <message>
        <source>loop overload</source>
        <translation>Regelkreis überlastet</translation>
    </message>
    <message>
        <source>not tripped</source>
        <translation>nicht abgeschaltet</translation>
    </message>
    <message>
        <source>%1 (fixed pump)</source>
        <translation>%1 (Konstantpumpe)</translation>
    </message>
    <message>
        <source>%1 (VSPC)</source>
        <translation>%1 (VSPC)</translation>
    </message>
    <message>
        <source>%1 (load sensing)</source>
        <translation>%1 (Load Sensing)</translation>
    </message>
    <message>
        <source>fixed pump</source>
        <translation>Konstantpumpe</translation>
    </message>
    <message>
        <source>load sensing</source>
        <translation>Load Sensing</translation>
    </message>
    <message>
        <source>%1: %2 consecutive failed transactions (last: %3) at t = %4 s</source>
        <translation>%1: %2 aufeinanderfolgende fehlgeschlagene Transaktionen (zuletzt: %3) bei t = %4 s</translation>
    </message>
    <message>
        <source>%1: %2 reads %3 at t = %4 s</source>
        <translation>%1: %2 liest %3 bei t = %4 s</translation>
    </message>
    <message>
        <source>%1: %2 = %3 %4 at t = %5 s</source>
        <translation>%1: %2 = %3 %4 bei t = %5 s</translation>
    </message>
    <message>
        <source>%1: every sensor unchanged for %2 cycles at t = %3 s</source>
        <translation>%1: alle Sensoren seit %2 Takten unverändert bei t = %3 s</translation>
    </message>
    <message>
        <source>%1: %2 V/s (limit %3 V/s) at t = %4 s</source>
        <translation>%1: %2 V/s (Grenze %3 V/s) bei t = %4 s</translation>
    </message>
    <message>
        <source>%1: %2 command %3 at t = %4 s</source>
        <translation>%1: Stellbefehl %2 = %3 bei t = %4 s</translation>
    </message>
    <message>
        <source>%1: |x - x_d| = %2 mm above %3 mm for longer than %4 ms at t = %5 s</source>
        <translation>%1: |x - x_d| = %2 mm über %3 mm länger als %4 ms bei t = %5 s</translation>
    </message>
    <message>
        <source>%1 (%2) at t = %3 s</source>
        <translation>%1 (%2) bei t = %3 s</translation>
    </message>
    <message>
        <source>%1 at t = %2 s</source>
        <translation>%1 bei t = %2 s</translation>
    </message>
    <message>
        <source>%1: %2 at t = %3 s. What to do: %4</source>
        <translation>%1: %2 bei t = %3 s. Abhilfe: %4</translation>
    </message>
    <message>
        <source>the device&apos;s status word (0x%1) reports a fault</source>
        <translation>das Statuswort des Geräts (0x%1) meldet einen Fehler</translation>
    </message>
    <message>
        <source>Clear the fault on the device (its manual says what the status bits mean; a register map can name them under the status signal&apos;s &quot;bits&quot;), then re-arm.</source>
        <translation>Den Fehler am Gerät beheben (seine Anleitung erklärt die Statusbits; eine Registerkarte kann sie unter &quot;bits&quot; des Statussignals benennen), dann entriegeln.</translation>
    </message>
    <message>
        <source>status word (%1 register %2) = 0x%3: %4</source>
        <translation>Statuswort (%1-Register %2) = 0x%3: %4</translation>
    </message>
    <message>
        <source>no bit set</source>
        <translation>kein Bit gesetzt</translation>
    </message>
    <message>
        <source>not active</source>
        <translation>nicht aktiv</translation>
    </message>
    <message>
        <source>timeout</source>
        <translation>Zeitüberschreitung</translation>
    </message>
    <message>
        <source>communication error</source>
        <translation>Kommunikationsfehler</translation>
    </message>
    <message>
        <source>bad reply</source>
        <translation>fehlerhafte Antwort</translation>
    </message>
    <message>
        <source>solver failure</source>
        <translation>Solver-Fehler</translation>
    </message>
    <message>
        <source>activation failed: %1</source>
        <translation>Aktivierung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>Connection refused</source>
        <translation>Verbindung abgelehnt</translation>
    </message>
    <message>
        <source>Connection timed out</source>
        <translation>Zeitüberschreitung beim Verbindungsaufbau</translation>
    </message>
    <message>
        <source>Connection reset by peer</source>
        <translation>Verbindung von der Gegenstelle zurückgesetzt</translation>
    </message>
    <message>
        <source>No route to host</source>
        <translation>Keine Route zum Zielrechner</translation>
    </message>
    <message>
        <source>Network is unreachable</source>
        <translation>Netzwerk nicht erreichbar</translation>
    </message>
    <message>
        <source>Broken pipe</source>
        <translation>Verbindung unterbrochen</translation>
    </message>
    <message>
        <source>Resource temporarily unavailable</source>
        <translation>Ressource vorübergehend nicht verfügbar</translation>
    </message>
    <message>
        <source>Operation now in progress</source>
        <translation>Vorgang läuft bereits</translation>
    </message>
    <message>
        <source>Illegal function</source>
        <translation>Unzulässige Funktion</translation>
    </message>
    <message>
        <source>Illegal data address</source>
        <translation>Unzulässige Datenadresse</translation>
    </message>
    <message>
        <source>Illegal data value</source>
        <translation>Unzulässiger Datenwert</translation>
    </message>
    <message>
        <source>Slave device or server failure</source>
        <translation>Fehler im Slave-Gerät oder Server</translation>
    </message>
    <message>
        <source>Slave device or server is busy</source>
        <translation>Slave-Gerät oder Server ist beschäftigt</translation>
    </message>
    <message>
        <source>Invalid data</source>
        <translation>Ungültige Daten</translation>
    </message>
    <message>
        <source>Too many data</source>
        <translation>Zu viele Daten</translation>
    </message>
    <message>
        <source>Response not from requested slave</source>
        <translation>Antwort nicht vom angefragten Slave</translation>
    </message>
    <message>
        <source>Harmonic 0.20 - 0.15 cos(2 pi 0.2 t) m, alpha %1 (paper Figs 4-7, 9)</source>
        <translation>Harmonisch 0,20 - 0,15 cos(2 pi 0,2 t) m, alpha %1 (Artikel Abb. 4-7, 9)</translation>
    </message>
    <message>
        <source>Harmonic 0.20 - 0.15 cos(2 pi 0.2 t) m, alpha %1 (paper Fig 8)</source>
        <translation>Harmonisch 0,20 - 0,15 cos(2 pi 0,2 t) m, alpha %1 (Artikel Abb. 8)</translation>
    </message>
    <message>
        <source>Multi-step quintic moves 0.05-0.35 m, alpha %1 (paper Figs 10-12)</source>
        <translation>Mehrstufige Quintik-Fahrten 0,05-0,35 m, alpha %1 (Artikel Abb. 10-12)</translation>
    </message>
    <message>
        <source>Alpha trade-off study: 0.20 - 0.15 cos(2 pi 0.4 t) m on the non-ideal plant</source>
        <translation>Alpha-Abwägungsstudie: 0,20 - 0,15 cos(2 pi 0,4 t) m an der nicht idealen Strecke</translation>
    </message>
    <message>
        <source>Figs 4-7, 9: measured on the rig (sensor noise, valve deadband, unstated load).</source>
        <translation>Abb. 4-7, 9: am Prüfstand gemessen (Sensorrauschen, Ventil-Totzone, nicht angegebene Last).</translation>
    </message>
    <message>
        <source>Fig 8: slightly smaller tracking error than alpha 0.86, more energy; no figures given.</source>
        <translation>Abb. 8: etwas kleinerer Folgefehler als bei alpha 0,86, mehr Energie; keine Zahlen angegeben.</translation>
    </message>
    <message>
        <source>Figs 10-12: savings &apos;about&apos; 62 % and 90 %; energies derived from them.</source>
        <translation>Abb. 10-12: Einsparungen „etwa“ 62 % und 90 %; Energien daraus abgeleitet.</translation>
    </message>
    <message>
        <source>reference</source>
        <translation>Referenz</translation>
    </message>
    <message>
        <source>nonideal</source>
        <translation>nicht ideal</translation>
    </message>
    <message>
        <source>custom</source>
        <translation>benutzerdefiniert</translation>
    </message>
    <message>
        <source>run %1</source>
        <translation>Lauf %1</translation>
    </message>
    <message>
        <source>alpha = %1</source>
        <translation>alpha = %1</translation>
    </message>
    <message>
        <source>step</source>
        <translation>Einzelschritt</translation>
    </message>
    <message>
        <source>rig in use by another master</source>
        <translation>Prüfstand von einem anderen Master belegt</translation>
    </message>
    <message>
        <source>%1: %2 consecutive failed transactions (first: %3; last: %4) at t = %5 s</source>
        <translation>%1: %2 aufeinanderfolgende fehlgeschlagene Transaktionen (zuerst: %3; zuletzt: %4) bei t = %5 s</translation>
    </message>
    <message>
        <source>%1 at t = %2 s: %3</source>
        <translation>%1 bei t = %2 s: %3</translation>
    </message>
    <message>
        <source>%1 (%2) at t = %3 s: %4</source>
        <translation>%1 (%2) bei t = %3 s: %4</translation>
    </message>
    <message>
        <source>%1: %2 % of the ticks skipped (limit %3 %); the rig&apos;s reply time %4 ms (median of the last %5 exchanges, longest %6 ms) against the %7 ms control period at t = %8 s</source>
        <translation>%1: %2 % der Takte übersprungen (Grenze %3 %); Antwortzeit des Prüfstands %4 ms (Median der letzten %5 Transaktionen, längste %6 ms) bei %7 ms Regeltakt bei t = %8 s</translation>
    </message>
    <message>
        <source>%1: %2 % of the ticks skipped (limit %3 %); the rig&apos;s reply time %4 ms (median of the last %5 exchanges, longest %6 ms) against the %7 ms control period, so the loop itself is late (machine load or stalls) at t = %8 s</source>
        <translation>%1: %2 % der Takte übersprungen (Grenze %3 %); Antwortzeit des Prüfstands %4 ms (Median der letzten %5 Transaktionen, längste %6 ms) bei %7 ms Regeltakt, also ist der Regelkreis selbst zu spät (Rechnerlast oder Hänger) bei t = %8 s</translation>
    </message>
    <message>
        <source>modbus://%1: %2</source>
        <translation>modbus://%1: %2</translation>
    </message>
    <message>
        <source>rig in use by another master: %1; stop the other client&apos;s run or wait for it to end, then start again</source>
        <translation>Prüfstand von einem anderen Master belegt: %1; den Lauf des anderen Clients beenden oder sein Ende abwarten, dann neu starten</translation>
    </message>
    <message>
        <source>rig in use by another master: %1</source>
        <translation>Prüfstand von einem anderen Master belegt: %1</translation>
    </message>
    <message>
        <source>another client controls the rig: function %1 refused with exception 6 (server device busy)</source>
        <translation>ein anderer Client steuert den Prüfstand: Funktion %1 mit Ausnahme 6 abgelehnt (Gerät beschäftigt)</translation>
    </message>
    <message>
        <source>another client writes the rig&apos;s outputs: holding register %1 (%2) reads 0x%3, this console wrote 0x%4</source>
        <translation>ein anderer Client schreibt die Ausgänge des Prüfstands: Holding-Register %1 (%2) liest 0x%3, diese Konsole schrieb 0x%4</translation>
    </message>
    <message>
        <source>another client writes the rig&apos;s outputs: its heartbeat (holding register %1) went from %2 to %3 within 50 ms without this console</source>
        <translation>ein anderer Client schreibt die Ausgänge des Prüfstands: sein Lebenszeichen (Holding-Register %1) ging ohne diese Konsole innerhalb von 50 ms von %2 auf %3</translation>
    </message>
    <message>
        <source>safe output: the enable coil off failed (%1); the valve and PRV commands at 0 were written</source>
        <translation>sicherer Ausgang: Abschalten der Freigabe (Coil) fehlgeschlagen (%1); Ventil- und PRV-Befehl 0 wurden geschrieben</translation>
    </message>
    <message>
        <source>safe output: the enable coil off failed (%1); the valve and PRV commands at 0 failed (%2)</source>
        <translation>sicherer Ausgang: Abschalten der Freigabe (Coil) fehlgeschlagen (%1); Ventil- und PRV-Befehl 0 fehlgeschlagen (%2)</translation>
    </message>
    <message>
        <source>warning</source>
        <translation>Warnung</translation>
    </message>
    <message>
        <source>recording failed: %1</source>
        <translation>Aufzeichnung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>%1; the run goes on unrecorded (recording.on_failure = continue)</source>
        <translation>%1; der Lauf geht ohne Aufzeichnung weiter (recording.on_failure = continue)</translation>
    </message>
    <message>
        <source>recording failed</source>
        <translation>Aufzeichnung fehlgeschlagen</translation>
    </message>
</context>
<context>
    <name>ehss::ui</name>
    <message>
        <source>trip at %1</source>
        <translation>Auslösung bei %1</translation>
    </message>
    <message>
        <source>%1 trips</source>
        <translation>%1 Auslösungen</translation>
    </message>
    <message>
        <source>gaps</source>
        <translation>Lücken</translation>
    </message>
    <message>
        <source>hold</source>
        <translation>Halten</translation>
    </message>
    <message>
        <source>%1 holds</source>
        <translation>%1 Halte</translation>
    </message>
    <message>
        <source>cut short</source>
        <translation>abgebrochen</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>and %1 more, %2 in all</source>
        <translation>und %1 weitere, %2 insgesamt</translation>
    </message>
    <message>
        <source>Tripped (left out of the fit):</source>
        <translation>Ausgelöst (nicht angepasst):</translation>
    </message>
    <message>
        <source>Ticks without rows (a communication fault or skipped ticks; kept in the fit):</source>
        <translation>Takte ohne Zeilen (ein Kommunikationsfehler oder ausgelassene Takte; in der Anpassung behalten):</translation>
    </message>
    <message>
        <source>Paused, holding (kept in the fit):</source>
        <translation>Angehalten, haltend (in der Anpassung behalten):</translation>
    </message>
    <message>
        <source>Cut short: the recording has no end marker.</source>
        <translation>Abgebrochen: die Aufzeichnung hat keine Endmarke.</translation>
    </message>
    <message>
        <source>No trip, hold or missing rows.</source>
        <translation>Keine Auslösung, kein Halten, keine fehlenden Zeilen.</translation>
    </message>
</context>
<context>
    <name>ehss::ui::AboutDialog</name>
    <message>
        <source>%1 (built with %2)</source>
        <translation>%1 (gebaut mit %2)</translation>
    </message>
    <message>
        <source>&lt;h2&gt;EHSS Lab %1&lt;/h2&gt;</source>
        <translation>&lt;h2&gt;EHSS Lab %1&lt;/h2&gt;</translation>
    </message>
    <message>
        <source>&lt;p&gt;EHSS Lab simulates, and through a Modbus TCP backend operates, an energy-saving electro-hydraulic servo test rig: a single-rod cylinder positioned by a proportional valve and supplied by a fixed pump, a fixed pump with variable supply pressure control (VSPC) or a load-sensing pump, under ABSMC, SMC or PID control, with live charts, live tuning and an exact energy balance of each supply.&lt;/p&gt;</source>
        <translation>&lt;p&gt;EHSS Lab simuliert einen energiesparenden elektrohydraulischen Servo-Prüfstand und bedient ihn über ein Modbus-TCP-Backend: ein Differentialzylinder, positioniert von einem Proportionalventil und versorgt von einer Konstantpumpe, einer Konstantpumpe mit variabler Versorgungsdruckregelung (VSPC) oder einer Load-Sensing-Pumpe, geregelt mit ABSMC, SMC oder PID, mit Live-Diagrammen, Live-Abstimmung und einer exakten Energiebilanz jeder Versorgung.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Built on&lt;/b&gt; (Qt at run time, the others as found at build time):&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Aufgebaut auf&lt;/b&gt; (Qt zur Laufzeit, die übrigen wie beim Bauen gefunden):&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Library</source>
        <translation>Bibliothek</translation>
    </message>
    <message>
        <source>Licence</source>
        <translation>Lizenz</translation>
    </message>
    <message>
        <source>Version</source>
        <translation>Version</translation>
    </message>
    <message>
        <source>About EHSS Lab</source>
        <translation>Über EHSS Lab</translation>
    </message>
</context>
<context>
    <name>ehss::ui::AlphaExplorer</name>
    <message>
        <source>Sweep</source>
        <translation>Variieren</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>click loads as overlay</source>
        <translation>Klick lädt als Überlagerung</translation>
    </message>
    <message>
        <source>alpha from</source>
        <translation>alpha von</translation>
    </message>
    <message>
        <source>to</source>
        <translation>bis</translation>
    </message>
    <message>
        <source>step</source>
        <translation>Schritt</translation>
    </message>
    <message>
        <source>mean |e| [mm]</source>
        <translation>mittleres |e| [mm]</translation>
    </message>
    <message>
        <source>max margin [bar]</source>
        <translation>max. Reserve [bar]</translation>
    </message>
    <message>
        <source>loading alpha = %1</source>
        <translation>lade alpha = %1</translation>
    </message>
    <message>
        <source>Click a point to load its traces into the charts; Shift+click to overlay.</source>
        <translation>Einen Punkt anklicken, um seine Verläufe in die Diagramme zu laden; Umschalt+Klick überlagert.</translation>
    </message>
    <message>
        <source>alpha range [%1, %2] step %3 is not valid: need from &lt;= to and step &gt; 0</source>
        <translation>alpha-Bereich [%1, %2] mit Schritt %3 ist ungültig: nötig sind von &lt;= bis und Schritt &gt; 0</translation>
    </message>
    <message>
        <source>alpha range [%1, %2] is outside the allowed [0.05, 1]</source>
        <translation>alpha-Bereich [%1, %2] liegt außerhalb des erlaubten [0.05, 1]</translation>
    </message>
    <message>
        <source>sweeping %1 points...</source>
        <translation>berechne %1 Punkte …</translation>
    </message>
    <message>
        <source>alpha %1 failed: %2</source>
        <translation>alpha %1 fehlgeschlagen: %2</translation>
    </message>
    <message>
        <source>%1 / %2 points</source>
        <translation>%1 / %2 Punkte</translation>
    </message>
    <message>
        <source>cancelled after %1 points</source>
        <translation>abgebrochen nach %1 Punkten</translation>
    </message>
    <message>
        <source>done: %1 points; click one to load its traces</source>
        <translation>fertig: %1 Punkte; einen anklicken, um seine Verläufe zu laden</translation>
    </message>
    <message>
        <source>Supply energy E vs mean tracking error</source>
        <translation>Versorgungsenergie E über mittlerem Schleppfehler</translation>
    </message>
    <message>
        <source>E [kJ]</source>
        <translation>E [kJ]</translation>
    </message>
    <message>
        <source>Supply energy E vs max pressure margin</source>
        <translation>Versorgungsenergie E über max. Druckreserve</translation>
    </message>
    <message>
        <source>loaded</source>
        <translation>geladen</translation>
    </message>
    <message>
        <source>overlay</source>
        <translation>Überlagerung</translation>
    </message>
    <message>
        <source>%1 front</source>
        <translation>%1-Front</translation>
    </message>
    <message>
        <source>alpha = %1, %2</source>
        <translation>alpha = %1, %2</translation>
    </message>
    <message>
        <source>energy %1 kJ</source>
        <translation>Energie %1 kJ</translation>
    </message>
    <message>
        <source>mean |e| %1 mm, max |e| %2 mm</source>
        <translation>mittleres |e| %1 mm, max. |e| %2 mm</translation>
    </message>
    <message>
        <source>max margin %1 bar</source>
        <translation>max. Reserve %1 bar</translation>
    </message>
    <message>
        <source>experiment: %1</source>
        <translation>Experiment: %1</translation>
    </message>
    <message>
        <source>controller: %1</source>
        <translation>Regler: %1</translation>
    </message>
    <message>
        <source>plant: %1</source>
        <translation>Strecke: %1</translation>
    </message>
    <message>
        <source>loaded in the charts</source>
        <translation>in die Diagramme geladen</translation>
    </message>
    <message>
        <source>overlay in the charts</source>
        <translation>in den Diagrammen überlagert</translation>
    </message>
    <message>
        <source>loaded: alpha = %1</source>
        <translation>geladen: alpha = %1</translation>
    </message>
    <message>
        <source>overlay: alpha = %1</source>
        <translation>Überlagerung: alpha = %1</translation>
    </message>
    <message>
        <source>loaded %1</source>
        <translation>%1 geladen</translation>
    </message>
    <message>
        <source>overlay %1</source>
        <translation>Überlagerung %1</translation>
    </message>
    <message>
        <source>Charts: alpha = %1</source>
        <translation>Diagramme: alpha = %1</translation>
    </message>
    <message>
        <source>Sweep %1</source>
        <translation>%1 variieren</translation>
    </message>
    <message>
        <source>Select the %1 experiment (non-ideal plant) and sweep the same alpha range</source>
        <translation>Das Experiment %1 (nichtideale Strecke) wählen und denselben alpha-Bereich variieren</translation>
    </message>
    <message>
        <source>%1 knee</source>
        <translation>%1-Knie</translation>
    </message>
    <message>
        <source>The experiment changed: the earlier sweep is cleared; press Sweep to sweep this one.</source>
        <translation>Das Experiment hat gewechselt: Die frühere Variation ist gelöscht; Variieren drücken, um dieses zu variieren.</translation>
    </message>
    <message>
        <source>knee %1</source>
        <translation>Knie %1</translation>
    </message>
    <message>
        <source>alpha %1 - %2</source>
        <translation>alpha %1 - %2</translation>
    </message>
    <message>
        <source>&lt;b&gt;Alpha has no tracking cost on %1.&lt;/b&gt; Over %2 the mean tracking error moves by %3 mm only (%4 % of %5 mm; a cost is at least %6 mm and %7 %): alpha trades energy against pressure margin alone.</source>
        <translation>&lt;b&gt;Alpha kostet auf %1 keine Folgegenauigkeit.&lt;/b&gt; Über %2 ändert sich der mittlere Folgefehler nur um %3 mm (%4 % von %5 mm; ein Preis wären mindestens %6 mm und %7 %): alpha tauscht allein Energie gegen Druckreserve.</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; (non-ideal plant) shows the tracking cost and its knee.</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; (nichtideale Strecke) zeigt den Preis an Folgegenauigkeit und sein Knie.</translation>
    </message>
    <message>
        <source>%1 from %2 to %3 mm</source>
        <translation>%1 von %2 bis %3 mm</translation>
    </message>
    <message>
        <source>%1 at alpha %2</source>
        <translation>%1 bei alpha %2</translation>
    </message>
    <message>
        <source>&lt;b&gt;Alpha costs tracking on %1.&lt;/b&gt; Over %2 the mean tracking error moves: %3.</source>
        <translation>&lt;b&gt;Alpha kostet auf %1 Folgegenauigkeit.&lt;/b&gt; Über %2 ändert sich der mittlere Folgefehler: %3.</translation>
    </message>
    <message>
        <source>Knee (triangle): %1; beyond it more alpha saves little energy and costs tracking.</source>
        <translation>Knie (Dreieck): %1; jenseits davon spart mehr alpha kaum Energie und kostet Folgegenauigkeit.</translation>
    </message>
</context>
<context>
    <name>ehss::ui::BackendSettings</name>
    <message>
        <source>sim (simulated rig) or modbus://HOST:PORT (hardware rig); the list offers the recent rig connections. The window always opens on sim.</source>
        <translation>sim (simulierter Prüfstand) oder modbus://HOST:PORT (realer Prüfstand); die Liste bietet die letzten Prüfstandsverbindungen. Das Fenster öffnet immer mit sim.</translation>
    </message>
    <message>
        <source>Rig connection</source>
        <translation>Prüfstandsverbindung</translation>
    </message>
    <message>
        <source>Backend</source>
        <translation>Backend</translation>
    </message>
    <message>
        <source>hardware backend &apos;%1&apos; is not available in this build; runs will refuse to start</source>
        <translation>Hardware-Backend &apos;%1&apos; ist in diesem Build nicht verfügbar; Läufe werden nicht starten</translation>
    </message>
    <message>
        <source>recent rig connection</source>
        <translation>letzte Prüfstandsverbindung</translation>
    </message>
</context>
<context>
    <name>ehss::ui::CalibrateDialog</name>
    <message>
        <source>Calibrate the model to recordings</source>
        <translation>Modell an Aufzeichnungen kalibrieren</translation>
    </message>
    <message>
        <source>&amp;Start</source>
        <translation>&amp;Start</translation>
    </message>
    <message>
        <source>Ca&amp;ncel fit</source>
        <translation>Anpassung ab&amp;brechen</translation>
    </message>
    <message>
        <source>Stop the fit at the next evaluation; its best point so far is kept</source>
        <translation>Die Anpassung bei der nächsten Auswertung beenden; ihr bisher bester Punkt bleibt erhalten</translation>
    </message>
    <message>
        <source>&amp;Apply to model</source>
        <translation>Ins &amp;Modell übernehmen</translation>
    </message>
    <message>
        <source>Set the fitted values in the window&apos;s parameters (saved with File &gt; Save setup)</source>
        <translation>Die angepassten Werte in die Parameter des Fensters setzen (gespeichert mit Datei &gt; Setup speichern)</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>Schließen</translation>
    </message>
    <message>
        <source>Add recordings, tick the parameters to fit, then Start.</source>
        <translation>Aufzeichnungen hinzufügen, die anzupassenden Parameter ankreuzen, dann Start.</translation>
    </message>
    <message>
        <source>Recordings</source>
        <translation>Aufzeichnungen</translation>
    </message>
    <message>
        <source>Add…</source>
        <translation>Hinzufügen…</translation>
    </message>
    <message>
        <source>Add shown run</source>
        <translation>Angezeigten Lauf hinzufügen</translation>
    </message>
    <message>
        <source>Fit the run the window shows (exported to a temporary file)</source>
        <translation>An den im Fenster angezeigten Lauf anpassen (in eine temporäre Datei exportiert)</translation>
    </message>
    <message>
        <source>Remove</source>
        <translation>Entfernen</translation>
    </message>
    <message>
        <source>Add recordings</source>
        <translation>Aufzeichnungen hinzufügen</translation>
    </message>
    <message>
        <source>Recordings (*.mat *.csv);;All files (*)</source>
        <translation>Aufzeichnungen (*.mat *.csv);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Parameters to fit</source>
        <translation>Anzupassende Parameter</translation>
    </message>
    <message>
        <source>Fit</source>
        <translation>Anpassen</translation>
    </message>
    <message>
        <source>Parameter</source>
        <translation>Parameter</translation>
    </message>
    <message>
        <source>Unit</source>
        <translation>Einheit</translation>
    </message>
    <message>
        <source>Nominal</source>
        <translation>Nominal</translation>
    </message>
    <message>
        <source>Low</source>
        <translation>Unten</translation>
    </message>
    <message>
        <source>High</source>
        <translation>Oben</translation>
    </message>
    <message>
        <source>Add parameter</source>
        <translation>Parameter hinzufügen</translation>
    </message>
    <message>
        <source>local (BOBYQA from the nominal values)</source>
        <translation>lokal (BOBYQA ab den Nominalwerten)</translation>
    </message>
    <message>
        <source>global (CRS2 over the bounds, then BOBYQA)</source>
        <translation>global (CRS2 über die Grenzen, dann BOBYQA)</translation>
    </message>
    <message>
        <source> s</source>
        <translation> s</translation>
    </message>
    <message>
        <source>Each window starts from the measured state, so drift cannot build up for longer</source>
        <translation>Jedes Fenster beginnt im gemessenen Zustand, so kann sich Drift nicht länger aufbauen</translation>
    </message>
    <message>
        <source>automatic</source>
        <translation>automatisch</translation>
    </message>
    <message>
        <source>Method</source>
        <translation>Verfahren</translation>
    </message>
    <message>
        <source>Window</source>
        <translation>Fenster</translation>
    </message>
    <message>
        <source>Evaluations</source>
        <translation>Auswertungen</translation>
    </message>
    <message>
        <source>Compared</source>
        <translation>Verglichen</translation>
    </message>
    <message>
        <source>%v of ~%m evaluations</source>
        <translation>%v von ~%m Auswertungen</translation>
    </message>
    <message>
        <source>Best cost per evaluation</source>
        <translation>Beste Kosten je Auswertung</translation>
    </message>
    <message>
        <source>evaluation</source>
        <translation>Auswertung</translation>
    </message>
    <message>
        <source>log10</source>
        <translation>log10</translation>
    </message>
    <message>
        <source>best cost</source>
        <translation>beste Kosten</translation>
    </message>
    <message>
        <source>Old value</source>
        <translation>Alter Wert</translation>
    </message>
    <message>
        <source>Fitted</source>
        <translation>Angepasst</translation>
    </message>
    <message>
        <source>95 % interval</source>
        <translation>95-%-Intervall</translation>
    </message>
    <message>
        <source>Identifiable</source>
        <translation>Identifizierbar</translation>
    </message>
    <message>
        <source>Measured and model, first recording&apos;s first lane</source>
        <translation>Gemessen und Modell, erste Spur der ersten Aufzeichnung</translation>
    </message>
    <message>
        <source>measured</source>
        <translation>gemessen</translation>
    </message>
    <message>
        <source>model before</source>
        <translation>Modell vorher</translation>
    </message>
    <message>
        <source>model fitted</source>
        <translation>Modell angepasst</translation>
    </message>
    <message>
        <source>Signal</source>
        <translation>Signal</translation>
    </message>
    <message>
        <source>%1: %2 bound &apos;%3&apos; is not a number (%4)</source>
        <translation>%1: %2 Grenze &apos;%3&apos; ist keine Zahl (%4)</translation>
    </message>
    <message>
        <source>low</source>
        <translation>untere</translation>
    </message>
    <message>
        <source>high</source>
        <translation>obere</translation>
    </message>
    <message>
        <source>%1: a recording is a .csv or .mat file</source>
        <translation>%1: eine Aufzeichnung ist eine .csv- oder .mat-Datei</translation>
    </message>
    <message>
        <source>%1: no such file</source>
        <translation>%1: Datei nicht vorhanden</translation>
    </message>
    <message>
        <source>%1 is already in the list</source>
        <translation>%1 ist schon in der Liste</translation>
    </message>
    <message>
        <source>added %1</source>
        <translation>%1 hinzugefügt</translation>
    </message>
    <message>
        <source>No run with samples is shown (run one, or show one in the Runs panel).</source>
        <translation>Kein Lauf mit Messwerten angezeigt (einen Lauf fahren oder einen in der Läufe-Ansicht anzeigen).</translation>
    </message>
    <message>
        <source>A run is still recording: stop it first.</source>
        <translation>Ein Lauf zeichnet noch auf: zuerst beenden.</translation>
    </message>
    <message>
        <source>No temporary folder for the export: %1</source>
        <translation>Kein temporärer Ordner für den Export: %1</translation>
    </message>
    <message>
        <source>%1: cannot export it for the fit: %2</source>
        <translation>%1: kann für die Anpassung nicht exportiert werden: %2</translation>
    </message>
    <message>
        <source>%1 (shown run)</source>
        <translation>%1 (angezeigter Lauf)</translation>
    </message>
    <message>
        <source>A fit is running: cancel it first.</source>
        <translation>Eine Anpassung läuft: zuerst abbrechen.</translation>
    </message>
    <message>
        <source>Add a recording to fit first.</source>
        <translation>Zuerst eine Aufzeichnung hinzufügen.</translation>
    </message>
    <message>
        <source>Tick at least one signal to compare.</source>
        <translation>Mindestens ein zu vergleichendes Signal ankreuzen.</translation>
    </message>
    <message>
        <source>Tick at least one parameter to fit.</source>
        <translation>Mindestens einen anzupassenden Parameter ankreuzen.</translation>
    </message>
    <message numerus="yes">
        <source>fitting %n parameter(s) to %1…</source>
        <translation>
            <numerusform>passe %n Parameter an %1 an…</numerusform>
            <numerusform>passe %n Parameter an %1 an…</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>%n recording(s)</source>
        <translation>
            <numerusform>%n Aufzeichnung</numerusform>
            <numerusform>%n Aufzeichnungen</numerusform>
        </translation>
    </message>
    <message>
        <source>cancelling: the fit stops at its next evaluation…</source>
        <translation>wird abgebrochen: die Anpassung endet bei ihrer nächsten Auswertung…</translation>
    </message>
    <message>
        <source>evaluation %1 (%2), best cost %3</source>
        <translation>Auswertung %1 (%2), beste Kosten %3</translation>
    </message>
    <message>
        <source>The fit failed: %1</source>
        <translation>Die Anpassung ist fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>Cancelled before the fit started (while reading the recordings).</source>
        <translation>Abgebrochen, bevor die Anpassung begann (beim Lesen der Aufzeichnungen).</translation>
    </message>
    <message>
        <source>%v evaluations</source>
        <translation>%v Auswertungen</translation>
    </message>
    <message>
        <source>cost %1 → %2 after %3 evaluations in %4 s</source>
        <translation>Kosten %1 → %2 nach %3 Auswertungen in %4 s</translation>
    </message>
    <message>
        <source>Cancelled, best so far: %1.</source>
        <translation>Abgebrochen, bisher bester Punkt: %1.</translation>
    </message>
    <message>
        <source>Done (%1, %2): %3.</source>
        <translation>Fertig (%1, %2): %3.</translation>
    </message>
    <message>
        <source>converged</source>
        <translation>konvergiert</translation>
    </message>
    <message>
        <source>RMS %1 (%2): %3</source>
        <translation>RMS %1 (%2): %3</translation>
    </message>
    <message>
        <source>cancelled, best so far</source>
        <translation>abgebrochen, bisher bester Punkt</translation>
    </message>
    <message>
        <source>fit done</source>
        <translation>Anpassung fertig</translation>
    </message>
    <message>
        <source>not determined</source>
        <translation>nicht bestimmt</translation>
    </message>
    <message>
        <source>yes</source>
        <translation>ja</translation>
    </message>
    <message>
        <source>NO</source>
        <translation>NEIN</translation>
    </message>
    <message>
        <source>, at a bound</source>
        <translation>, an einer Grenze</translation>
    </message>
    <message>
        <source>t [s]</source>
        <translation>t [s]</translation>
    </message>
    <message>
        <source>No fit result to apply yet.</source>
        <translation>Noch kein Anpassungsergebnis zum Übernehmen.</translation>
    </message>
    <message>
        <source>calibration (cancelled, best so far)</source>
        <translation>Kalibrierung (abgebrochen, bisher bester Punkt)</translation>
    </message>
    <message>
        <source>calibration</source>
        <translation>Kalibrierung</translation>
    </message>
    <message>
        <source>Not applied: %1</source>
        <translation>Nicht übernommen: %1</translation>
    </message>
    <message numerus="yes">
        <source>applied %n fitted value(s) to the model</source>
        <translation>
            <numerusform>%n angepassten Wert ins Modell übernommen</numerusform>
            <numerusform>%n angepasste Werte ins Modell übernommen</numerusform>
        </translation>
    </message>
    <message>
        <source>; kept (not identifiable): %1</source>
        <translation>; beibehalten (nicht identifizierbar): %1</translation>
    </message>
    <message>
        <source>Fit this parameter</source>
        <translation>Diesen Parameter anpassen</translation>
    </message>
    <message>
        <source>no fit yet</source>
        <translation>noch keine Anpassung</translation>
    </message>
    <message numerus="yes">
        <source>%n parameter(s) not identifiable from these recordings (highlighted): %1</source>
        <translation>
            <numerusform>%n Parameter aus diesen Aufzeichnungen nicht identifizierbar (hervorgehoben): %1</numerusform>
            <numerusform>%n Parameter aus diesen Aufzeichnungen nicht identifizierbar (hervorgehoben): %1</numerusform>
        </translation>
    </message>
    <message>
        <source>Automatic: 100 per parameter + 100 (local), 400 more per parameter (global)</source>
        <translation>Automatisch: 100 je Parameter + 100 (lokal), 400 weitere je Parameter (global)</translation>
    </message>
    <message>
        <source>Sa&amp;ve fitted values…</source>
        <translation>Angepasste Werte s&amp;peichern…</translation>
    </message>
    <message>
        <source>Write the values Apply would set as a parameter file (File &gt; Load parameters, ehss-cli run --params, the virtual rig)</source>
        <translation>Die Werte, die Übernehmen setzen würde, als Parameterdatei schreiben (Datei &gt; Parameter laden, ehss-cli run --params, der virtuelle Prüfstand)</translation>
    </message>
    <message>
        <source>Save fitted values</source>
        <translation>Angepasste Werte speichern</translation>
    </message>
    <message>
        <source>Parameter files (*.json);;All files (*)</source>
        <translation>Parameterdateien (*.json);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>File</source>
        <translation>Datei</translation>
    </message>
    <message>
        <source>Duration</source>
        <translation>Dauer</translation>
    </message>
    <message>
        <source>Supply</source>
        <translation>Versorgung</translation>
    </message>
    <message>
        <source>Trips, holds</source>
        <translation>Auslösungen, Halte</translation>
    </message>
    <message>
        <source>Trips (left out of the fit), holds and ticks without rows (kept) in the recording</source>
        <translation>Auslösungen (von der Anpassung ausgenommen), Halte und Takte ohne Zeilen (behalten) in der Aufzeichnung</translation>
    </message>
    <message>
        <source>Apply and save the non-identifiable values too</source>
        <translation>Auch die nicht identifizierbaren Werte übernehmen und speichern</translation>
    </message>
    <message>
        <source>The data do not determine them: by default Apply and Save keep them out</source>
        <translation>Die Daten bestimmen sie nicht: standardmäßig lassen Übernehmen und Speichern sie weg</translation>
    </message>
    <message>
        <source>Cost</source>
        <translation>Kosten</translation>
    </message>
    <message>
        <source>Measured and model</source>
        <translation>Messung und Modell</translation>
    </message>
    <message>
        <source>added %1: %2 (tripped rows are left out of the fit)</source>
        <translation>%1 hinzugefügt: %2 (ausgelöste Zeilen werden von der Anpassung ausgenommen)</translation>
    </message>
    <message>
        <source>Not added: %1</source>
        <translation>Nicht hinzugefügt: %1</translation>
    </message>
    <message>
        <source>%1: the model&apos;s value %2 is outside the bounds [%3, %4]: widen them</source>
        <translation>%1: der Modellwert %2 liegt außerhalb der Grenzen [%3, %4]: Grenzen erweitern</translation>
    </message>
    <message>
        <source>Warning: %1</source>
        <translation>Warnung: %1</translation>
    </message>
    <message numerus="yes">
        <source>%1, with %n warning(s) about the recordings</source>
        <translation>
            <numerusform>%1, mit %n Warnung zu den Aufzeichnungen</numerusform>
            <numerusform>%1, mit %n Warnungen zu den Aufzeichnungen</numerusform>
        </translation>
    </message>
    <message>
        <source>not assessed</source>
        <translation>nicht bewertet</translation>
    </message>
    <message>
        <source>the fit was cancelled: no interval</source>
        <translation>die Anpassung wurde abgebrochen: kein Intervall</translation>
    </message>
    <message>
        <source>%1: %2 -&gt; %3 %4 (%5 .. %6)</source>
        <translation>%1: %2 -&gt; %3 %4 (%5 .. %6)</translation>
    </message>
    <message>
        <source>Nothing applied: no fitted parameter is identifiable (tick &quot;Apply and save the non-identifiable values too&quot; to apply them anyway).</source>
        <translation>Nichts übernommen: kein angepasster Parameter ist identifizierbar (&quot;Auch die nicht identifizierbaren Werte übernehmen und speichern&quot; ankreuzen, um sie trotzdem zu übernehmen).</translation>
    </message>
    <message>
        <source>No fit result to save yet.</source>
        <translation>Noch kein Ergebnis zum Speichern.</translation>
    </message>
    <message>
        <source>Nothing saved: no fitted parameter is identifiable (tick &quot;Apply and save the non-identifiable values too&quot; to save them anyway).</source>
        <translation>Nichts gespeichert: kein angepasster Parameter ist identifizierbar (&quot;Auch die nicht identifizierbaren Werte übernehmen und speichern&quot; ankreuzen, um sie trotzdem zu speichern).</translation>
    </message>
    <message>
        <source>Not saved: %1: %2</source>
        <translation>Nicht gespeichert: %1: %2</translation>
    </message>
    <message numerus="yes">
        <source>saved %n fitted value(s) to %1 (File &gt; Load parameters reads it)</source>
        <translation>
            <numerusform>%n angepassten Wert in %1 gespeichert (Datei &gt; Parameter laden liest ihn)</numerusform>
            <numerusform>%n angepasste Werte in %1 gespeichert (Datei &gt; Parameter laden liest sie)</numerusform>
        </translation>
    </message>
    <message>
        <source>; left out (not identifiable): %1</source>
        <translation>; weggelassen (nicht identifizierbar): %1</translation>
    </message>
    <message>
        <source>Bulk modulus</source>
        <translation>Kompressionsmodul</translation>
    </message>
    <message>
        <source>Moving mass</source>
        <translation>Bewegte Masse</translation>
    </message>
    <message>
        <source>Viscous damping</source>
        <translation>Viskose Dämpfung</translation>
    </message>
    <message>
        <source>Load force</source>
        <translation>Lastkraft</translation>
    </message>
    <message>
        <source>Coulomb friction</source>
        <translation>Coulomb-Reibung</translation>
    </message>
    <message>
        <source>Friction velocity scale</source>
        <translation>Geschwindigkeitsskala der Reibung</translation>
    </message>
    <message>
        <source>Internal leakage</source>
        <translation>Interne Leckage</translation>
    </message>
    <message>
        <source>External leakage</source>
        <translation>Externe Leckage</translation>
    </message>
    <message>
        <source>Dead volume, chamber 1</source>
        <translation>Totvolumen, Kammer 1</translation>
    </message>
    <message>
        <source>Dead volume, chamber 2</source>
        <translation>Totvolumen, Kammer 2</translation>
    </message>
    <message>
        <source>End-stop stiffness</source>
        <translation>Endanschlagsteifigkeit</translation>
    </message>
    <message>
        <source>End-stop damping</source>
        <translation>Endanschlagdämpfung</translation>
    </message>
    <message>
        <source>Valve flow gain</source>
        <translation>Ventil-Durchflussverstärkung</translation>
    </message>
    <message>
        <source>Pump time constant</source>
        <translation>Pumpen-Zeitkonstante</translation>
    </message>
    <message>
        <source>Relief valve time constant</source>
        <translation>Zeitkonstante des Druckbegrenzungsventils</translation>
    </message>
    <message>
        <source>Relief valve gain</source>
        <translation>Verstärkung des Druckbegrenzungsventils</translation>
    </message>
    <message>
        <source>Load-sensing margin</source>
        <translation>Load-Sensing-Differenzdruck</translation>
    </message>
    <message>
        <source>Supply pressure deficit</source>
        <translation>Druckdefizit der Versorgung</translation>
    </message>
    <message>
        <source>LS pump oil bulk modulus</source>
        <translation>LS-Pumpe: Kompressionsmodul des Öls</translation>
    </message>
    <message>
        <source>LS pump relief flow gain</source>
        <translation>LS-Pumpe: Durchflussverstärkung des DBV</translation>
    </message>
    <message>
        <source>LS pump throttle coefficient</source>
        <translation>LS-Pumpe: Drosselbeiwert</translation>
    </message>
    <message>
        <source>LS pump swash-plate gain</source>
        <translation>LS-Pumpe: Schwenkwinkelverstärkung</translation>
    </message>
    <message>
        <source>Valve spool time constant</source>
        <translation>Zeitkonstante des Ventilschiebers</translation>
    </message>
    <message>
        <source>Valve deadband</source>
        <translation>Ventil-Totzone</translation>
    </message>
    <message>
        <source>Valve hysteresis</source>
        <translation>Ventil-Hysterese</translation>
    </message>
    <message>
        <source>VSPC valve opening α</source>
        <translation>VSPC-Ventilöffnung α</translation>
    </message>
    <message>
        <source>at t = %1 for %2 (%3 rows)</source>
        <translation>bei t = %1 für %2 (%3 Zeilen)</translation>
    </message>
    <message>
        <source>after t = %1 for %2 (%3 ticks)</source>
        <translation>nach t = %1 für %2 (%3 Takte)</translation>
    </message>
</context>
<context>
    <name>ehss::ui::Channels</name>
    <message>
        <source>Fixed pump</source>
        <translation>Konstantpumpe</translation>
    </message>
    <message>
        <source>VSPC</source>
        <translation>VSPC</translation>
    </message>
    <message>
        <source>Load sensing</source>
        <translation>Load Sensing</translation>
    </message>
</context>
<context>
    <name>ehss::ui::ChartsPanel</name>
    <message>
        <source>Lane:</source>
        <translation>Versorgung:</translation>
    </message>
    <message>
        <source>Supply whose signals the position, error, pressure and command charts show</source>
        <translation>Versorgung, deren Signale die Diagramme für Position, Fehler, Drücke und Stellgrößen zeigen</translation>
    </message>
    <message>
        <source>Rolling window</source>
        <translation>Gleitendes Fenster</translation>
    </message>
    <message>
        <source>Whole run</source>
        <translation>Ganzer Lauf</translation>
    </message>
    <message>
        <source>Zoomed (manual)</source>
        <translation>Gezoomt (manuell)</translation>
    </message>
    <message>
        <source>Length of the rolling window</source>
        <translation>Länge des gleitenden Fensters</translation>
    </message>
    <message>
        <source>Follow</source>
        <translation>Folgen</translation>
    </message>
    <message>
        <source>Follow the live edge again (or double-click a chart). Wheel: zoom time, Shift+wheel: zoom values, drag: pan</source>
        <translation>Wieder dem aktuellen Ende folgen (oder Doppelklick in ein Diagramm). Mausrad: Zeit zoomen, Umschalt+Mausrad: Werte zoomen, Ziehen: verschieben</translation>
    </message>
    <message>
        <source>time in s</source>
        <translation>Zeit in s</translation>
    </message>
    <message>
        <source>Wheel: zoom time · Shift+wheel: zoom values · drag: pan · hover: read-out · double-click: follow the live edge</source>
        <translation>Mausrad: Zeit zoomen · Umschalt+Mausrad: Werte zoomen · Ziehen: verschieben · Darüberfahren: Ablesen · Doppelklick: dem aktuellen Ende folgen</translation>
    </message>
    <message>
        <source>Position</source>
        <translation>Position</translation>
    </message>
    <message>
        <source>Pressures</source>
        <translation>Drücke</translation>
    </message>
    <message>
        <source>Commands</source>
        <translation>Stellgrößen</translation>
    </message>
    <message>
        <source>Pump flow (all supplies)</source>
        <translation>Pumpenförderstrom (alle Versorgungen)</translation>
    </message>
    <message>
        <source>x_d</source>
        <translation>x_d</translation>
    </message>
    <message>
        <source>x</source>
        <translation>x</translation>
    </message>
    <message>
        <source>e</source>
        <translation>e</translation>
    </message>
    <message>
        <source>p1</source>
        <translation>p1</translation>
    </message>
    <message>
        <source>p2</source>
        <translation>p2</translation>
    </message>
    <message>
        <source>ps</source>
        <translation>ps</translation>
    </message>
    <message>
        <source>p_sd</source>
        <translation>p_sd</translation>
    </message>
    <message>
        <source>margin</source>
        <translation>Reserve</translation>
    </message>
    <message>
        <source>u_d</source>
        <translation>u_d</translation>
    </message>
    <message>
        <source>u_rv</source>
        <translation>u_rv</translation>
    </message>
    <message>
        <source>overlay: %1</source>
        <translation>Überlagerung: %1</translation>
    </message>
    <message>
        <source>position [mm]</source>
        <translation>Position [mm]</translation>
    </message>
    <message>
        <source>e = x - x_d [mm]</source>
        <translation>e = x - x_d [mm]</translation>
    </message>
    <message>
        <source>pressure [bar]</source>
        <translation>Druck [bar]</translation>
    </message>
    <message>
        <source>command [V]</source>
        <translation>Stellgröße [V]</translation>
    </message>
    <message>
        <source>pump flow [L/min]</source>
        <translation>Förderstrom [L/min]</translation>
    </message>
    <message>
        <source>Tracking error e = x - x_d</source>
        <translation>Schleppfehler e = x - x_d</translation>
    </message>
    <message>
        <source>overlay</source>
        <translation>Überlagerung</translation>
    </message>
    <message>
        <source>approach</source>
        <translation>Anfahren</translation>
    </message>
    <message>
        <source>tripped</source>
        <translation>ausgelöst</translation>
    </message>
    <message>
        <source>hold</source>
        <translation>Halten</translation>
    </message>
    <message>
        <source>t [s]</source>
        <translation>t [s]</translation>
    </message>
    <message>
        <source>x twin</source>
        <translation>x Zwilling</translation>
    </message>
    <message>
        <source>p1 twin</source>
        <translation>p1 Zwilling</translation>
    </message>
    <message>
        <source>p2 twin</source>
        <translation>p2 Zwilling</translation>
    </message>
    <message>
        <source>ps twin</source>
        <translation>ps Zwilling</translation>
    </message>
    <message>
        <source>r_x</source>
        <translation>r_x</translation>
    </message>
    <message>
        <source>r_p1</source>
        <translation>r_p1</translation>
    </message>
    <message>
        <source>r_p2</source>
        <translation>r_p2</translation>
    </message>
    <message>
        <source>r_ps</source>
        <translation>r_ps</translation>
    </message>
    <message>
        <source>Pressures (twin dashed)</source>
        <translation>Drücke (Zwilling gestrichelt)</translation>
    </message>
    <message>
        <source>What the time axis shows: the last seconds (rolling window), the whole run, or the range zoomed to</source>
        <translation>Was die Zeitachse zeigt: die letzten Sekunden (gleitendes Fenster), den ganzen Lauf oder den gezoomten Bereich</translation>
    </message>
    <message>
        <source>&amp;Charts</source>
        <translation>&amp;Diagramme</translation>
    </message>
    <message>
        <source>Shown for a run with a shadow twin</source>
        <translation>Gezeigt für einen Lauf mit Schattenzwilling</translation>
    </message>
    <message>
        <source>Charts</source>
        <translation>Diagramme</translation>
    </message>
    <message>
        <source>Choose the charts shown; the others make room (kept for the next start)</source>
        <translation>Die gezeigten Diagramme wählen; die übrigen machen Platz (bleibt für den nächsten Start)</translation>
    </message>
    <message>
        <source>supply: %1</source>
        <translation>Versorgung: %1</translation>
    </message>
    <message>
        <source>alpha = %1</source>
        <translation>alpha = %1</translation>
    </message>
    <message>
        <source>Twin residuals relative to their alarm thresholds</source>
        <translation>Zwillingsresiduen relativ zu ihren Alarmschwellen</translation>
    </message>
    <message>
        <source>x threshold</source>
        <translation>x Schwelle</translation>
    </message>
    <message>
        <source>(measured - twin) / threshold</source>
        <translation>(gemessen - Zwilling) / Schwelle</translation>
    </message>
    <message>
        <source>threshold</source>
        <translation>Schwelle</translation>
    </message>
    <message>
        <source>%1 = %2 x threshold (%3)</source>
        <translation>%1 = %2 x Schwelle (%3)</translation>
    </message>
</context>
<context>
    <name>ehss::ui::EnergyBars</name>
    <message>
        <source>not in this run</source>
        <translation>nicht in diesem Lauf</translation>
    </message>
    <message>
        <source>paper %1</source>
        <translation>Artikel %1</translation>
    </message>
    <message>
        <source>paper&apos;s figure</source>
        <translation>Wert des Artikels</translation>
    </message>
    <message>
        <source>useful</source>
        <translation>Nutzarbeit</translation>
    </message>
    <message>
        <source>metering</source>
        <translation>Drosselverlust</translation>
    </message>
    <message>
        <source>relief/overflow</source>
        <translation>Druckbegrenzung/Überlauf</translation>
    </message>
    <message>
        <source>leakage</source>
        <translation>Leckage</translation>
    </message>
    <message>
        <source>friction</source>
        <translation>Reibung</translation>
    </message>
    <message>
        <source>stored</source>
        <translation>gespeichert</translation>
    </message>
    <message>
        <source>  (%1 % saved)</source>
        <translation>  (%1 % gespart)</translation>
    </message>
    <message>
        <source>≈ %1 paper-style estimate</source>
        <translation>≈ %1 Schätzung nach Artikel</translation>
    </message>
</context>
<context>
    <name>ehss::ui::EnergyPanel</name>
    <message>
        <source>&lt;b&gt;Saved vs fixed pump&lt;/b&gt;&lt;table cellspacing=3&gt;&lt;tr&gt;&lt;td&gt;&lt;/td&gt;&lt;td&gt;&lt;i&gt;this run&lt;/i&gt;&lt;/td&gt;&lt;td&gt;&lt;i&gt;paper&lt;/i&gt;&lt;/td&gt;&lt;/tr&gt;</source>
        <translation>&lt;b&gt;Einsparung gegenüber Konstantpumpe&lt;/b&gt;&lt;table cellspacing=3&gt;&lt;tr&gt;&lt;td&gt;&lt;/td&gt;&lt;td&gt;&lt;i&gt;dieser Lauf&lt;/i&gt;&lt;/td&gt;&lt;td&gt;&lt;i&gt;Artikel&lt;/i&gt;&lt;/td&gt;&lt;/tr&gt;</translation>
    </message>
    <message>
        <source>&lt;tr&gt;&lt;td&gt;VSPC&lt;/td&gt;&lt;td&gt;&lt;b&gt;%1&lt;/b&gt;&lt;/td&gt;&lt;td&gt;%2&lt;/td&gt;&lt;/tr&gt;</source>
        <translation>&lt;tr&gt;&lt;td&gt;VSPC&lt;/td&gt;&lt;td&gt;&lt;b&gt;%1&lt;/b&gt;&lt;/td&gt;&lt;td&gt;%2&lt;/td&gt;&lt;/tr&gt;</translation>
    </message>
    <message>
        <source>&lt;tr&gt;&lt;td&gt;Load sensing&lt;/td&gt;&lt;td&gt;&lt;b&gt;%1&lt;/b&gt;&lt;/td&gt;&lt;td&gt;%2&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</source>
        <translation>&lt;tr&gt;&lt;td&gt;Load Sensing&lt;/td&gt;&lt;td&gt;&lt;b&gt;%1&lt;/b&gt;&lt;/td&gt;&lt;td&gt;%2&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</translation>
    </message>
    <message>
        <source> (paper-style)</source>
        <translation> (nach Artikel)</translation>
    </message>
    <message>
        <source>&lt;p&gt;The experiment has not run (approach to x_d(0)): no energy to compare.&lt;/p&gt;</source>
        <translation>&lt;p&gt;Das Experiment ist nicht gelaufen (Anfahrt auf x_d(0)): keine Energie zu vergleichen.&lt;/p&gt;</translation>
    </message>
</context>
<context>
    <name>ehss::ui::EventLog</name>
    <message>
        <source>t = %1 s (approach)</source>
        <translation>t = %1 s (Anfahrt)</translation>
    </message>
    <message>
        <source>t = %1 s</source>
        <translation>t = %1 s</translation>
    </message>
    <message>
        <source> (applied at t = %1 s)</source>
        <translation> (übernommen bei t = %1 s)</translation>
    </message>
    <message>
        <source> (pending)</source>
        <translation> (ausstehend)</translation>
    </message>
</context>
<context>
    <name>ehss::ui::HelpBrowser</name>
    <message>
        <source>User guide</source>
        <translation>Benutzerhandbuch</translation>
    </message>
    <message>
        <source>The charts</source>
        <translation>Die Diagramme</translation>
    </message>
    <message>
        <source>Supply architectures</source>
        <translation>Versorgungsarchitekturen</translation>
    </message>
    <message>
        <source>Alpha and the energy trade-off</source>
        <translation>Alpha und der Energie-Kompromiss</translation>
    </message>
    <message>
        <source>Controllers</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Sweeps and studies</source>
        <translation>Parameterstudien</translation>
    </message>
    <message>
        <source>Connecting a rig</source>
        <translation>Einen Prüfstand anschließen</translation>
    </message>
    <message>
        <source>EHSS Lab — User guide</source>
        <translation>EHSS Lab — Benutzerhandbuch</translation>
    </message>
    <message>
        <source>Back</source>
        <translation>Zurück</translation>
    </message>
    <message>
        <source>Previous page (Alt+Left)</source>
        <translation>Vorige Seite (Alt+Links)</translation>
    </message>
    <message>
        <source>Forward</source>
        <translation>Vor</translation>
    </message>
    <message>
        <source>Next page (Alt+Right)</source>
        <translation>Nächste Seite (Alt+Rechts)</translation>
    </message>
    <message>
        <source>Contents</source>
        <translation>Inhalt</translation>
    </message>
    <message>
        <source>The guide&apos;s first page</source>
        <translation>Die erste Seite des Handbuchs</translation>
    </message>
    <message>
        <source>no help page &apos;%1&apos;</source>
        <translation>keine Hilfeseite &apos;%1&apos;</translation>
    </message>
    <message>
        <source>EHSS Lab — User guide: %1</source>
        <translation>EHSS Lab — Benutzerhandbuch: %1</translation>
    </message>
</context>
<context>
    <name>ehss::ui::MainWindow</name>
    <message>
        <source>EHSS Lab — energy-saving electro-hydraulic servo</source>
        <translation>EHSS Lab — energiesparender elektrohydraulischer Servoantrieb</translation>
    </message>
    <message>
        <source>defaults</source>
        <translation>Voreinstellungen</translation>
    </message>
    <message>
        <source>Live charts</source>
        <translation>Live-Diagramme</translation>
    </message>
    <message>
        <source>Alpha explorer</source>
        <translation>Alpha-Explorer</translation>
    </message>
    <message>
        <source>Setup</source>
        <translation>Einrichtung</translation>
    </message>
    <message>
        <source>Live tuning</source>
        <translation>Live-Abstimmung</translation>
    </message>
    <message>
        <source>All parameters</source>
        <translation>Alle Parameter</translation>
    </message>
    <message>
        <source>Event log</source>
        <translation>Ereignisprotokoll</translation>
    </message>
    <message>
        <source>Energy comparison</source>
        <translation>Energievergleich</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>Run</source>
        <translation>Lauf</translation>
    </message>
    <message>
        <source> Backend </source>
        <translation> Backend </translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>Export run</source>
        <translation>Lauf exportieren</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Run</source>
        <translation>&amp;Lauf</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <source>&amp;User guide</source>
        <translation>&amp;Benutzerhandbuch</translation>
    </message>
    <message>
        <source>&amp;About EHSS Lab</source>
        <translation>Über &amp;EHSS Lab</translation>
    </message>
    <message>
        <source>About &amp;Qt</source>
        <translation>Über &amp;Qt</translation>
    </message>
    <message>
        <source>Help on this page</source>
        <translation>Hilfe zu dieser Seite</translation>
    </message>
    <message>
        <source>Help: %1</source>
        <translation>Hilfe: %1</translation>
    </message>
    <message>
        <source>Connection…</source>
        <translation>Verbindung…</translation>
    </message>
    <message>
        <source>Rig connection: host, port, unit id, reply timeout, register map</source>
        <translation>Prüfstandsverbindung: Host, Port, Unit-ID, Antwortzeitlimit, Registerkarte</translation>
    </message>
    <message>
        <source>Runs</source>
        <translation>Läufe</translation>
    </message>
    <message>
        <source>Unexported runs</source>
        <translation>Nicht exportierte Läufe</translation>
    </message>
    <message>
        <source>Full-resolution &amp;history…</source>
        <translation>&amp;Verlauf in voller Auflösung…</translation>
    </message>
    <message>
        <source>Full-resolution history</source>
        <translation>Verlauf in voller Auflösung</translation>
    </message>
    <message>
        <source>Run time the charts keep at full resolution (older samples as a min/max history; the full rate of a rig run is in its recording). From the next run:</source>
        <translation>Laufzeit, die die Diagramme in voller Auflösung behalten (ältere Messwerte als Min/Max-Verlauf; die volle Rate eines Prüfstandslaufs steht in seiner Aufzeichnung). Ab dem nächsten Lauf:</translation>
    </message>
    <message>
        <source>&amp;Calibrate…</source>
        <translation>&amp;Kalibrieren…</translation>
    </message>
    <message>
        <source>Fit plant and supply parameters to recordings and apply them to the model</source>
        <translation>Strecken- und Versorgungsparameter an Aufzeichnungen anpassen und ins Modell übernehmen</translation>
    </message>
    <message>
        <source>Open &amp;recordings folder</source>
        <translation>&amp;Aufzeichnungsordner öffnen</translation>
    </message>
    <message>
        <source>Recordings folder</source>
        <translation>Aufzeichnungsordner</translation>
    </message>
    <message>
        <source>The recordings folder %1 cannot be created (setting recordings/folder).</source>
        <translation>Der Aufzeichnungsordner %1 kann nicht angelegt werden (Einstellung recordings/folder).</translation>
    </message>
    <message>
        <source>The recordings are in %1; no file manager could be started to show it.</source>
        <translation>Die Aufzeichnungen liegen in %1; es ließ sich kein Dateimanager starten, um den Ordner zu zeigen.</translation>
    </message>
    <message>
        <source>Show the folder the rig runs are recorded to in the file manager</source>
        <translation>Den Ordner, in den die Prüfstandsläufe aufgezeichnet werden, im Dateimanager zeigen</translation>
    </message>
    <message numerus="yes">
        <source>%n run(s) of this session have not been exported:</source>
        <translation>
            <numerusform>%n Lauf dieser Sitzung wurde nicht exportiert:</numerusform>
            <numerusform>%n Läufe dieser Sitzung wurden nicht exportiert:</numerusform>
        </translation>
    </message>
    <message>
        <source>Export the shown run before quitting?</source>
        <translation>Den angezeigten Lauf vor dem Beenden exportieren?</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <source>Commission &amp;twin…</source>
        <translation>&amp;Zwilling in Betrieb nehmen…</translation>
    </message>
    <message>
        <source>The shadow twin&apos;s alarm thresholds from clean runs recorded on the rig in force</source>
        <translation>Die Alarmschwellen des Schattenzwillings aus sauberen Läufen, die auf dem aktiven Prüfstand aufgezeichnet wurden</translation>
    </message>
</context>
<context>
    <name>ehss::ui::ParameterLook</name>
    <message>
        <source>range %1 to %2%3</source>
        <translation>Bereich %1 bis %2%3</translation>
    </message>
</context>
<context>
    <name>ehss::ui::ParameterUndo</name>
    <message>
        <source>&amp;Undo parameter edit</source>
        <translation>Parameteränderung &amp;rückgängig</translation>
    </message>
    <message>
        <source>&amp;Redo parameter edit</source>
        <translation>Parameteränderung &amp;wiederholen</translation>
    </message>
    <message>
        <source>nothing to undo</source>
        <translation>nichts rückgängig zu machen</translation>
    </message>
    <message>
        <source>nothing to redo</source>
        <translation>nichts zu wiederholen</translation>
    </message>
    <message>
        <source>%1 was changed since (now %2, this step left it at %3): not %4</source>
        <translation>%1 wurde seitdem geändert (jetzt %2, dieser Schritt hinterließ %3): nicht %4</translation>
    </message>
    <message>
        <source>undone</source>
        <translation>rückgängig gemacht</translation>
    </message>
    <message>
        <source>redone</source>
        <translation>wiederholt</translation>
    </message>
    <message numerus="yes">
        <source>%n more</source>
        <translation>
            <numerusform>%n weiterer</numerusform>
            <numerusform>%n weitere</numerusform>
        </translation>
    </message>
    <message>
        <source>%1 -&gt; %2</source>
        <translation>%1 -&gt; %2</translation>
    </message>
    <message>
        <source>&amp;Undo %1</source>
        <translation>&amp;Rückgängig: %1</translation>
    </message>
    <message>
        <source>&amp;Redo %1</source>
        <translation>&amp;Wiederholen: %1</translation>
    </message>
    <message>
        <source>Undo the last parameter edit (Ctrl+Z); logged as an edit</source>
        <translation>Letzte Parameteränderung rückgängig machen (Strg+Z); als Änderung protokolliert</translation>
    </message>
    <message>
        <source>Redo the parameter edit last undone (Ctrl+Shift+Z)</source>
        <translation>Zuletzt rückgängig gemachte Parameteränderung wiederholen (Strg+Umschalt+Z)</translation>
    </message>
    <message numerus="yes">
        <source>Set %n parameter(s) as follows? The change is logged as edits and can be undone (Ctrl+Z).</source>
        <translation>
            <numerusform>%n Parameter wie folgt setzen? Die Änderung wird als Änderung protokolliert und kann rückgängig gemacht werden (Strg+Z).</numerusform>
            <numerusform>%n Parameter wie folgt setzen? Die Änderungen werden als Änderungen protokolliert und können rückgängig gemacht werden (Strg+Z).</numerusform>
        </translation>
    </message>
    <message>
        <source>
… and %1 more</source>
        <translation>
… und %1 weitere</translation>
    </message>
</context>
<context>
    <name>ehss::ui::RigConnectionDialog</name>
    <message>
        <source>Rig connection</source>
        <translation>Prüfstandsverbindung</translation>
    </message>
    <message>
        <source>IPv4 address or host name of the Modbus TCP server (coupler, PLC, ehss-virtual-rig)</source>
        <translation>IPv4-Adresse oder Hostname des Modbus-TCP-Servers (Koppler, SPS, ehss-virtual-rig)</translation>
    </message>
    <message>
        <source>&amp;Host</source>
        <translation>&amp;Host</translation>
    </message>
    <message>
        <source>TCP port, 1..65535 (Modbus: 502; ehss-virtual-rig: 1502)</source>
        <translation>TCP-Port, 1..65535 (Modbus: 502; ehss-virtual-rig: 1502)</translation>
    </message>
    <message>
        <source>&amp;Port</source>
        <translation>&amp;Port</translation>
    </message>
    <message>
        <source>from the register map</source>
        <translation>aus der Registerkarte</translation>
    </message>
    <message>
        <source>Modbus unit identifier, 0..255; the lowest value uses the register map&apos;s</source>
        <translation>Modbus-Unit-ID, 0..255; der kleinste Wert nimmt die der Registerkarte</translation>
    </message>
    <message>
        <source>&amp;Unit id</source>
        <translation>&amp;Unit-ID</translation>
    </message>
    <message>
        <source> ms</source>
        <translation> ms</translation>
    </message>
    <message>
        <source>Reply timeout per transaction, 1..1000 ms; 3 failed transactions in a row trip the communication-loss interlock</source>
        <translation>Antwortzeitlimit je Transaktion, 1..1000 ms; 3 fehlgeschlagene Transaktionen in Folge lösen die Verriegelung bei Kommunikationsverlust aus</translation>
    </message>
    <message>
        <source>Reply &amp;timeout</source>
        <translation>Antwort&amp;zeitlimit</translation>
    </message>
    <message>
        <source>built-in virtual-rig map</source>
        <translation>eingebaute Karte des virtuellen Prüfstands</translation>
    </message>
    <message>
        <source>Register map (JSON): registers, scaling, enable, heartbeat, status, safety limits</source>
        <translation>Registerkarte (JSON): Register, Skalierung, Freigabe, Lebenszeichen, Status, Sicherheitsgrenzen</translation>
    </message>
    <message>
        <source>&amp;Browse…</source>
        <translation>&amp;Durchsuchen…</translation>
    </message>
    <message>
        <source>Register map</source>
        <translation>Registerkarte</translation>
    </message>
    <message>
        <source>Register map (*.json)</source>
        <translation>Registerkarte (*.json)</translation>
    </message>
    <message>
        <source>Register &amp;map</source>
        <translation>Register&amp;karte</translation>
    </message>
    <message>
        <source>&amp;Check</source>
        <translation>&amp;Prüfen</translation>
    </message>
    <message>
        <source>Validate the settings and load the register map (no connection is made)</source>
        <translation>Einstellungen prüfen und die Registerkarte laden (es wird keine Verbindung aufgebaut)</translation>
    </message>
    <message>
        <source>host is empty; give an IPv4 address or a host name</source>
        <translation>Host ist leer; eine IPv4-Adresse oder einen Hostnamen angeben</translation>
    </message>
    <message>
        <source>Settings are valid; the register map loads. The connection is made when a run starts.</source>
        <translation>Die Einstellungen sind gültig; die Registerkarte lädt. Die Verbindung wird beim Start eines Laufs aufgebaut.</translation>
    </message>
</context>
<context>
    <name>ehss::ui::RunActions</name>
    <message>
        <source>&amp;Start</source>
        <translation>&amp;Start</translation>
    </message>
    <message>
        <source>Start or resume the run (F5)</source>
        <translation>Lauf starten oder fortsetzen (F5)</translation>
    </message>
    <message>
        <source>&amp;Pause</source>
        <translation>&amp;Pause</translation>
    </message>
    <message>
        <source>Pause the run, or resume a paused one; the charts keep what was recorded (F6)</source>
        <translation>Lauf anhalten oder einen angehaltenen fortsetzen; die Diagramme behalten das Aufgezeichnete (F6)</translation>
    </message>
    <message>
        <source>S&amp;tep</source>
        <translation>&amp;Einzelschritt</translation>
    </message>
    <message>
        <source>One control tick while paused (F10)</source>
        <translation>Ein Regeltakt, während angehalten (F10)</translation>
    </message>
    <message>
        <source>St&amp;op</source>
        <translation>St&amp;opp</translation>
    </message>
    <message>
        <source>Stop the run, safe output (Shift+F5)</source>
        <translation>Lauf beenden, sicherer Ausgang (Umschalt+F5)</translation>
    </message>
    <message>
        <source>&amp;Reset</source>
        <translation>&amp;Zurücksetzen</translation>
    </message>
    <message>
        <source>Discard the run and get ready for a new one (Ctrl+R)</source>
        <translation>Lauf verwerfen und einen neuen vorbereiten (Strg+R)</translation>
    </message>
    <message>
        <source>&amp;Emergency stop</source>
        <translation>&amp;Not-Halt</translation>
    </message>
    <message>
        <source>Safe output now: valve centred, PRV to minimum, enable off; latches (Esc)</source>
        <translation>Sofort sicherer Ausgang: Ventil in Mittelstellung, DBV auf Minimum, Freigabe aus; verriegelt (Esc)</translation>
    </message>
    <message>
        <source>Re-&amp;arm</source>
        <translation>&amp;Entriegeln</translation>
    </message>
    <message>
        <source>Acknowledge a trip or emergency stop: a tripped run ends, the next run can start</source>
        <translation>Auslösung oder Not-Halt quittieren: ein ausgelöster Lauf endet, der nächste kann starten</translation>
    </message>
    <message>
        <source>EMERGENCY STOP: safe output latched; Re-arm acknowledges it</source>
        <translation>NOT-HALT: sicherer Ausgang verriegelt; Entriegeln quittiert ihn</translation>
    </message>
    <message>
        <source>Re-arm: %1</source>
        <translation>Entriegeln: %1</translation>
    </message>
    <message>
        <source>&amp;Resume</source>
        <translation>&amp;Fortsetzen</translation>
    </message>
</context>
<context>
    <name>ehss::ui::RunBanner</name>
    <message>
        <source>Re-arm</source>
        <translation>Entriegeln</translation>
    </message>
    <message>
        <source>SAFETY TRIP at t = %1 s: %2</source>
        <translation>SICHERHEITSAUSLÖSUNG bei t = %1 s: %2</translation>
    </message>
    <message>
        <source>Acknowledge the trip once its cause is cleared: the run ends, a new one can start</source>
        <translation>Die Auslösung quittieren, sobald ihre Ursache behoben ist: der Lauf endet, ein neuer kann starten</translation>
    </message>
    <message>
        <source>SAFETY TRIP: %1</source>
        <translation>SICHERHEITSAUSLÖSUNG: %1</translation>
    </message>
    <message>
        <source>Likely cause: %1</source>
        <translation>Wahrscheinliche Ursache: %1</translation>
    </message>
    <message>
        <source>Safe output latched: valve centred, PRV at its minimum, enable off. The run has ended: clear the cause, then Re-arm to acknowledge it and start a new run.</source>
        <translation>Sicherer Ausgang verriegelt: Ventil in Mittelstellung, PRV auf Minimum, Freigabe aus. Der Lauf ist beendet: die Ursache beheben, dann Entriegeln zum Quittieren und einen neuen Lauf starten.</translation>
    </message>
    <message>
        <source>WARNING: %1</source>
        <translation>WARNUNG: %1</translation>
    </message>
</context>
<context>
    <name>ehss::ui::RunController</name>
    <message>
        <source>Resume: %1</source>
        <translation>Fortsetzen: %1</translation>
    </message>
    <message>
        <source>Cannot start</source>
        <translation>Start nicht möglich</translation>
    </message>
    <message>
        <source>A sweep point is loading; start when it is shown.</source>
        <translation>Ein Studienpunkt wird geladen; starten Sie, sobald er angezeigt wird.</translation>
    </message>
    <message>
        <source>Select at least one supply (fixed, VSPC, load sensing).</source>
        <translation>Mindestens eine Versorgung wählen (Konstantpumpe, VSPC, Load Sensing).</translation>
    </message>
    <message>
        <source>run %1: %2, %3, %4 on %5, speed %6</source>
        <translation>Lauf %1: %2, %3, %4 auf %5, Geschwindigkeit %6</translation>
    </message>
    <message>
        <source>real time</source>
        <translation>Echtzeit</translation>
    </message>
    <message>
        <source>as fast as possible</source>
        <translation>so schnell wie möglich</translation>
    </message>
    <message>
        <source>Connecting to %1 ...</source>
        <translation>Verbinde mit %1 ...</translation>
    </message>
    <message>
        <source>start refused (%1): %2</source>
        <translation>Start verweigert (%1): %2</translation>
    </message>
    <message>
        <source>Hardware backend not available</source>
        <translation>Hardware-Backend nicht verfügbar</translation>
    </message>
    <message>
        <source>Cannot start the run</source>
        <translation>Der Lauf kann nicht gestartet werden</translation>
    </message>
    <message>
        <source>recording the run at full rate to %1</source>
        <translation>Lauf wird mit voller Rate aufgezeichnet nach %1</translation>
    </message>
    <message>
        <source>charts keep %1 s at full resolution from the next run</source>
        <translation>Diagramme behalten ab dem nächsten Lauf %1 s in voller Auflösung</translation>
    </message>
    <message>
        <source>The recordings folder %1 cannot be created; every rig run is recorded there (setting recordings/folder).</source>
        <translation>Der Aufzeichnungsordner %1 kann nicht angelegt werden; jeder Prüfstandslauf wird dort aufgezeichnet (Einstellung recordings/folder).</translation>
    </message>
    <message>
        <source>the built-in register map</source>
        <translation>die eingebaute Registerkarte</translation>
    </message>
    <message>
        <source>Start on the rig</source>
        <translation>Start auf dem Prüfstand</translation>
    </message>
    <message>
        <source>Start %1 on the rig at %2 (%3, unit id %4)?

The actuator will move: first to x_d(0) = %5 mm at up to %6 mm/s if it rests elsewhere, then through the experiment. Esc is the emergency stop.</source>
        <translation>%1 auf dem Prüfstand unter %2 starten (%3, Unit-ID %4)?

Der Antrieb wird sich bewegen: zuerst auf x_d(0) = %5 mm mit bis zu %6 mm/s, falls er woanders steht, dann durch das Experiment. Esc ist der Not-Halt.</translation>
    </message>
    <message>
        <source>from the map</source>
        <translation>aus der Karte</translation>
    </message>
    <message>
        <source>hardware start on %1 cancelled by the operator</source>
        <translation>Hardware-Start auf %1 durch den Bediener abgebrochen</translation>
    </message>
    <message>
        <source>hardware start on %1 confirmed by the operator</source>
        <translation>Hardware-Start auf %1 durch den Bediener bestätigt</translation>
    </message>
    <message>
        <source>Pause: %1</source>
        <translation>Pause: %1</translation>
    </message>
    <message>
        <source>Step: %1</source>
        <translation>Schritt: %1</translation>
    </message>
    <message>
        <source>Stop: %1</source>
        <translation>Stopp: %1</translation>
    </message>
    <message>
        <source>twin: %1 more alarm(s) of %2 not listed: a run keeps its first %3 per lane</source>
        <translation>Zwilling: %1 weitere Alarm(e) von %2 nicht aufgeführt: ein Lauf behält die ersten %3 je Spur</translation>
    </message>
    <message>
        <source>recorded %1 rows to %2 (%3 samples dropped)</source>
        <translation>%1 Zeilen nach %2 aufgezeichnet (%3 Abtastwerte verworfen)</translation>
    </message>
    <message>
        <source>The recording %1 is incomplete: %2 (%3 rows are on disk).</source>
        <translation>Die Aufzeichnung %1 ist unvollständig: %2 (%3 Zeilen sind auf der Festplatte).</translation>
    </message>
    <message>
        <source>Run failed</source>
        <translation>Lauf fehlgeschlagen</translation>
    </message>
    <message>
        <source>Recording failed</source>
        <translation>Aufzeichnung fehlgeschlagen</translation>
    </message>
    <message>
        <source>run finished</source>
        <translation>Lauf beendet</translation>
    </message>
    <message>
        <source>Discard the run?</source>
        <translation>Lauf verwerfen?</translation>
    </message>
    <message>
        <source>%1 has not been exported. Reset discards it.</source>
        <translation>%1 wurde nicht exportiert. Zurücksetzen verwirft ihn.</translation>
    </message>
</context>
<context>
    <name>ehss::ui::RunExporter</name>
    <message>
        <source>no run yet</source>
        <translation>noch kein Lauf</translation>
    </message>
    <message>
        <source>&amp;Export run (CSV)…</source>
        <translation>Lauf &amp;exportieren (CSV)…</translation>
    </message>
    <message>
        <source>Export %1</source>
        <translation>%1 exportieren</translation>
    </message>
    <message>
        <source>Export chart (PNG/SVG)</source>
        <translation>Diagramm exportieren (PNG/SVG)</translation>
    </message>
    <message>
        <source>%1x resolution</source>
        <translation>%1-fache Auflösung</translation>
    </message>
    <message>
        <source>Export chart</source>
        <translation>Diagramm exportieren</translation>
    </message>
    <message>
        <source>PNG (*.png);;SVG (*.svg)</source>
        <translation>PNG (*.png);;SVG (*.svg)</translation>
    </message>
    <message>
        <source>CSV (*.csv);;MAT (*.mat)</source>
        <translation>CSV (*.csv);;MAT (*.mat)</translation>
    </message>
    <message>
        <source>Nothing to export</source>
        <translation>Nichts zu exportieren</translation>
    </message>
    <message>
        <source>There is no run with samples to export (start a run, or show one in the Runs panel).</source>
        <translation>Es gibt keinen Lauf mit Messwerten zum Exportieren (einen Lauf starten oder einen im Bereich Läufe anzeigen).</translation>
    </message>
    <message>
        <source>exported %1 ticks of %2 to %3 (MAT)</source>
        <translation>%1 Takte von %2 nach %3 exportiert (MAT)</translation>
    </message>
    <message>
        <source>exported %1 rows of %2 to %3 (CSV)</source>
        <translation>%1 Zeilen von %2 nach %3 exportiert (CSV)</translation>
    </message>
    <message>
        <source>Export failed</source>
        <translation>Export fehlgeschlagen</translation>
    </message>
    <message>
        <source>%1: cannot write the chart image at %2x</source>
        <translation>%1: Diagrammbild in %2-facher Auflösung kann nicht geschrieben werden</translation>
    </message>
    <message>
        <source>chart exported to %1 (%2x)</source>
        <translation>Diagramm nach %1 exportiert (%2x)</translation>
    </message>
    <message>
        <source>%1: %2, alpha %3</source>
        <translation>%1: %2, alpha %3</translation>
    </message>
    <message>
        <source>%1, started %2</source>
        <translation>%1, gestartet %2</translation>
    </message>
</context>
<context>
    <name>ehss::ui::RunLibrary</name>
    <message>
        <source>last run</source>
        <translation>letzter Lauf</translation>
    </message>
    <message>
        <source>%1: %2, %3, %4 (%5)</source>
        <translation>%1: %2, %3, %4 (%5)</translation>
    </message>
    <message>
        <source>%1 discarded</source>
        <translation>%1 verworfen</translation>
    </message>
    <message>
        <source>Complete: t = 0 - %1 s for every supply.</source>
        <translation>Vollständig: t = 0 - %1 s für jede Versorgung.</translation>
    </message>
    <message>
        <source>INCOMPLETE (%1): every figure covers t = 0 - %2 s of the planned %3 s, the same interval for every supply.</source>
        <translation>UNVOLLSTÄNDIG (%1): jede Zahl gilt für t = 0 - %2 s der geplanten %3 s, dasselbe Intervall für jede Versorgung.</translation>
    </message>
    <message>
        <source>no run yet: %1 (the paper&apos;s figures for it)</source>
        <translation>noch kein Lauf: %1 (die Werte des Artikels dazu)</translation>
    </message>
    <message>
        <source>Runs</source>
        <translation>Läufe</translation>
    </message>
    <message>
        <source>run %1 is no longer kept (the last %2 runs are)</source>
        <translation>Lauf %1 wird nicht mehr aufbewahrt (nur die letzten %2 Läufe)</translation>
    </message>
    <message>
        <source>Run in progress</source>
        <translation>Lauf aktiv</translation>
    </message>
    <message>
        <source>Stop the live run before showing another one.</source>
        <translation>Den laufenden Lauf beenden, bevor ein anderer angezeigt wird.</translation>
    </message>
    <message>
        <source>showing %1</source>
        <translation>zeige %1</translation>
    </message>
</context>
<context>
    <name>ehss::ui::RunsPanel</name>
    <message>
        <source>Run</source>
        <translation>Lauf</translation>
    </message>
    <message>
        <source>Experiment</source>
        <translation>Experiment</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Backend</source>
        <translation>Backend</translation>
    </message>
    <message>
        <source>Supply</source>
        <translation>Versorgung</translation>
    </message>
    <message>
        <source>Energy [kJ]</source>
        <translation>Energie [kJ]</translation>
    </message>
    <message>
        <source>Saved vs fixed</source>
        <translation>Einsparung ggü. Konstantpumpe</translation>
    </message>
    <message>
        <source>max |e| [mm]</source>
        <translation>max. |e| [mm]</translation>
    </message>
    <message>
        <source>mean |e| [mm]</source>
        <translation>mittleres |e| [mm]</translation>
    </message>
    <message>
        <source>rms e [mm]</source>
        <translation>Effektivwert e [mm]</translation>
    </message>
    <message>
        <source>max margin [bar]</source>
        <translation>max. Reserve [bar]</translation>
    </message>
    <message>
        <source>peak flow [L/min]</source>
        <translation>max. Förderstrom [L/min]</translation>
    </message>
    <message>
        <source>Show</source>
        <translation>Anzeigen</translation>
    </message>
    <message>
        <source>Show the selected run in the charts and the energy panel</source>
        <translation>Den gewählten Lauf in den Diagrammen und im Energievergleich anzeigen</translation>
    </message>
    <message>
        <source>Overlay</source>
        <translation>Überlagern</translation>
    </message>
    <message>
        <source>Draw the selected run over the one shown</source>
        <translation>Den gewählten Lauf über den angezeigten zeichnen</translation>
    </message>
    <message>
        <source>Clear overlay</source>
        <translation>Überlagerung entfernen</translation>
    </message>
    <message>
        <source>The last %1 runs are kept (samples, parameters, events).</source>
        <translation>Die letzten %1 Läufe werden aufbewahrt (Messwerte, Parameter, Ereignisse).</translation>
    </message>
    <message>
        <source>Paper-style estimate from the driven lane&apos;s ps trace (not run)</source>
        <translation>Schätzung nach Artikel aus dem ps-Verlauf der betriebenen Versorgung (nicht gefahren)</translation>
    </message>
    <message>
        <source> (shown)</source>
        <translation> (angezeigt)</translation>
    </message>
    <message>
        <source> (overlay)</source>
        <translation> (Überlagerung)</translation>
    </message>
    <message>
        <source>(running or stopped before the end)</source>
        <translation>(läuft oder vor dem Ende beendet)</translation>
    </message>
    <message>
        <source> (paper-style)</source>
        <translation> (nach Artikel)</translation>
    </message>
    <message>
        <source>alpha</source>
        <translation>alpha</translation>
    </message>
    <message>
        <source>rig</source>
        <translation>Prüfstand</translation>
    </message>
    <message>
        <source>run %1</source>
        <translation>Lauf %1</translation>
    </message>
    <message>
        <source>other experiment %1</source>
        <translation>anderes Experiment %1</translation>
    </message>
    <message>
        <source>profile %1</source>
        <translation>Profil %1</translation>
    </message>
    <message>
        <source>+%1 more</source>
        <translation>+%1 weitere</translation>
    </message>
    <message>
        <source>same parameters</source>
        <translation>gleiche Parameter</translation>
    </message>
    <message>
        <source>Profile</source>
        <translation>Profil</translation>
    </message>
    <message>
        <source>Plant profile the run&apos;s parameters describe (rig: the rig&apos;s own plant)</source>
        <translation>Streckenprofil, das die Parameter des Laufs beschreiben (Prüfstand: dessen eigene Strecke)</translation>
    </message>
    <message>
        <source>
(differs between the listed runs)</source>
        <translation>
(unterscheidet sich zwischen den aufgeführten Läufen)</translation>
    </message>
    <message>
        <source> (incomplete: %1 of %2 s)</source>
        <translation> (unvollständig: %1 von %2 s)</translation>
    </message>
</context>
<context>
    <name>ehss::ui::SetupController</name>
    <message>
        <source>Experiment</source>
        <translation>Experiment</translation>
    </message>
    <message>
        <source>controller</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Setup not applied</source>
        <translation>Einrichtung nicht übernommen</translation>
    </message>
    <message>
        <source>%1 (%2)</source>
        <translation>%1 (%2)</translation>
    </message>
    <message>
        <source>experiment %1: its own parameters</source>
        <translation>Experiment %1: seine eigenen Parameter</translation>
    </message>
    <message>
        <source>experiment %1: its own parameters; not applied, offered in the setup: %2 from %3</source>
        <translation>Experiment %1: seine eigenen Parameter; nicht übernommen, im Aufbau angeboten: %2 aus %3</translation>
    </message>
    <message>
        <source>Profile</source>
        <translation>Profil</translation>
    </message>
    <message>
        <source>plant profile: %1</source>
        <translation>Streckenprofil: %1</translation>
    </message>
    <message>
        <source>values of %1</source>
        <translation>Werte aus %1</translation>
    </message>
    <message>
        <source>setup</source>
        <translation>Einrichtung</translation>
    </message>
    <message>
        <source>Parameters not loaded</source>
        <translation>Parameter nicht geladen</translation>
    </message>
    <message>
        <source>Parameters not applied</source>
        <translation>Parameter nicht übernommen</translation>
    </message>
    <message>
        <source>%1: every value already as fitted</source>
        <translation>%1: alle Werte schon wie angepasst</translation>
    </message>
    <message>
        <source>%1 applied: %2</source>
        <translation>%1 übernommen: %2</translation>
    </message>
</context>
<context>
    <name>ehss::ui::SetupFiles</name>
    <message>
        <source>Setup (*.json)</source>
        <translation>Einrichtung (*.json)</translation>
    </message>
    <message>
        <source>&amp;Open setup…</source>
        <translation>Einrichtung ö&amp;ffnen…</translation>
    </message>
    <message>
        <source>Open setup</source>
        <translation>Einrichtung öffnen</translation>
    </message>
    <message>
        <source>Save setup</source>
        <translation>Einrichtung speichern</translation>
    </message>
    <message>
        <source>&amp;Save setup…</source>
        <translation>Einrichtung &amp;speichern…</translation>
    </message>
    <message>
        <source>Save setup &amp;as…</source>
        <translation>Einrichtung speichern &amp;unter…</translation>
    </message>
    <message>
        <source>Recent setups</source>
        <translation>Zuletzt verwendete Einrichtungen</translation>
    </message>
    <message>
        <source>CSV reference</source>
        <translation>CSV-Sollwertverlauf</translation>
    </message>
    <message>
        <source>CSV (*.csv);;All files (*)</source>
        <translation>CSV (*.csv);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Import CSV reference…</source>
        <translation>CSV-Sollwertverlauf importieren…</translation>
    </message>
    <message>
        <source>Load &amp;parameters…</source>
        <translation>&amp;Parameter laden…</translation>
    </message>
    <message>
        <source>Load parameters</source>
        <translation>Parameter laden</translation>
    </message>
    <message>
        <source>Parameter files (*.json);;All files (*)</source>
        <translation>Parameterdateien (*.json);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Cannot load setup</source>
        <translation>Einrichtung kann nicht geladen werden</translation>
    </message>
    <message>
        <source>loaded %1</source>
        <translation>%1 geladen</translation>
    </message>
    <message>
        <source>Cannot save setup</source>
        <translation>Einrichtung kann nicht gespeichert werden</translation>
    </message>
    <message>
        <source>saved %1</source>
        <translation>%1 gespeichert</translation>
    </message>
    <message>
        <source>the last session</source>
        <translation>letzte Sitzung</translation>
    </message>
    <message>
        <source>opened on the simulation; the last rig connection %1 is in the backend list (not connected)</source>
        <translation>mit der Simulation geöffnet; die letzte Prüfstandsverbindung %1 steht in der Backend-Liste (nicht verbunden)</translation>
    </message>
    <message>
        <source>restored from the last session (differ from the defaults): %1</source>
        <translation>aus der letzten Sitzung wiederhergestellt (abweichend von der Voreinstellung): %1</translation>
    </message>
</context>
<context>
    <name>ehss::ui::SetupPanel</name>
    <message>
        <source>Ramp (custom)</source>
        <translation>Rampe (eigene)</translation>
    </message>
    <message>
        <source>Step list (custom)</source>
        <translation>Sprungfolge (eigene)</translation>
    </message>
    <message>
        <source>CSV reference file</source>
        <translation>CSV-Sollwertdatei</translation>
    </message>
    <message>
        <source>return to start</source>
        <translation>zurück zum Start</translation>
    </message>
    <message>
        <source>from</source>
        <translation>von</translation>
    </message>
    <message>
        <source>to</source>
        <translation>bis</translation>
    </message>
    <message>
        <source>speed</source>
        <translation>Geschwindigkeit</translation>
    </message>
    <message>
        <source>hold</source>
        <translation>halten</translation>
    </message>
    <message>
        <source>Moves &apos;start_s duration_s target_mm&apos;, separated by &apos;;&apos;</source>
        <translation>Bewegungen &apos;start_s dauer_s ziel_mm&apos;, getrennt durch &apos;;&apos;</translation>
    </message>
    <message>
        <source>start</source>
        <translation>Start</translation>
    </message>
    <message>
        <source>moves</source>
        <translation>Bewegungen</translation>
    </message>
    <message>
        <source>time s, position m</source>
        <translation>Zeit s, Position m</translation>
    </message>
    <message>
        <source>Browse…</source>
        <translation>Durchsuchen…</translation>
    </message>
    <message>
        <source>ABSMC</source>
        <translation>ABSMC</translation>
    </message>
    <message>
        <source>Adaptive backstepping sliding-mode control (the paper&apos;s)</source>
        <translation>Adaptive Backstepping-Sliding-Mode-Regelung (die des Artikels)</translation>
    </message>
    <message>
        <source>SMC</source>
        <translation>SMC</translation>
    </message>
    <message>
        <source>PID</source>
        <translation>PID</translation>
    </message>
    <message>
        <source>as fast as possible</source>
        <translation>so schnell wie möglich</translation>
    </message>
    <message>
        <source>Experiment</source>
        <translation>Experiment</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>Regler</translation>
    </message>
    <message>
        <source>Supplies</source>
        <translation>Versorgungen</translation>
    </message>
    <message>
        <source>Profile</source>
        <translation>Profil</translation>
    </message>
    <message>
        <source>Speed</source>
        <translation>Tempo</translation>
    </message>
    <message>
        <source>A rig drives the load-sensing supply only: the fixed pump and VSPC are paper-style estimates from its ps trace, not runs.</source>
        <translation>Ein Prüfstand betreibt nur die Load-Sensing-Versorgung: Konstantpumpe und VSPC sind Schätzungen nach Artikel aus ihrem ps-Verlauf, keine Läufe.</translation>
    </message>
    <message>
        <source>≈ %1</source>
        <translation>≈ %1</translation>
    </message>
    <message>
        <source>The rig drives the load-sensing supply only; this one is estimated from its ps trace (paper-style), not run</source>
        <translation>Der Prüfstand betreibt nur die Load-Sensing-Versorgung; diese wird aus deren ps-Verlauf geschätzt (nach Artikel), nicht gefahren</translation>
    </message>
    <message>
        <source>shadow twin</source>
        <translation>Schattenzwilling</translation>
    </message>
    <message>
        <source>Runs the model beside each lane, driven by the same commands, and charts the residuals measured - twin of x, v, p1, p2, ps. A residual monitor raises alarms (warnings in the event log and status bar, never a safety trip) naming the likely cause. The twin&apos;s model is the run&apos;s parameters (File &gt; Load parameters for a calibrated set). On by default for a rig, off for the simulation.</source>
        <translation>Lässt das Modell neben jeder Spur mitlaufen, angesteuert mit denselben Stellgrößen, und zeichnet die Residuen Messung - Zwilling von x, v, p1, p2, ps. Ein Residuenmonitor meldet Alarme (Warnungen im Ereignisprotokoll und in der Statusleiste, nie eine Sicherheitsabschaltung) mit der wahrscheinlichen Ursache. Das Modell des Zwillings sind die Parameter des Laufs (Datei &gt; Parameter laden für einen kalibrierten Satz). Voreingestellt an für einen Prüfstand, aus für die Simulation.</translation>
    </message>
    <message>
        <source>Twin</source>
        <translation>Zwilling</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>plant %1</source>
        <translation>Strecke %1</translation>
    </message>
    <message>
        <source>plant %1 (the experiment&apos;s: %2)</source>
        <translation>Strecke %1 (die des Experiments: %2)</translation>
    </message>
    <message>
        <source>Parameter</source>
        <translation>Parameter</translation>
    </message>
    <message>
        <source>Value</source>
        <translation>Wert</translation>
    </message>
    <message>
        <source>Default</source>
        <translation>Voreinstellung</translation>
    </message>
    <message>
        <source>Unit</source>
        <translation>Einheit</translation>
    </message>
    <message>
        <source>Restore</source>
        <translation>Wiederherstellen</translation>
    </message>
    <message>
        <source>Set these values again (each an edit in the event log)</source>
        <translation>Diese Werte wieder setzen (jeder eine Änderung im Ereignisprotokoll)</translation>
    </message>
    <message>
        <source>Dismiss</source>
        <translation>Verwerfen</translation>
    </message>
    <message>
        <source>Keep the experiment&apos;s own parameters</source>
        <translation>Die eigenen Parameter des Experiments behalten</translation>
    </message>
    <message>
        <source>The parameters&apos; plant factors (profile.*, sensor.*, load.profile) match no named profile; the setup&apos;s difference list names them. Choose a profile to set its factors.</source>
        <translation>Die Streckenfaktoren der Parameter (profile.*, sensor.*, load.profile) passen zu keinem benannten Profil; die Abweichungsliste des Aufbaus nennt sie. Ein gewähltes Profil setzt seine Faktoren.</translation>
    </message>
    <message>
        <source>The plant profile the parameters describe (MODEL.md section 7); choosing one sets its factors.</source>
        <translation>Das Streckenprofil, das die Parameter beschreiben (MODEL.md Abschnitt 7); ein gewähltes Profil setzt seine Faktoren.</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#7f8c8d;&apos;&gt;✓ %1&apos;s own parameters&lt;/span&gt;</source>
        <translation>&lt;span style=&apos;color:#7f8c8d;&apos;&gt;✓ die eigenen Parameter von %1&lt;/span&gt;</translation>
    </message>
    <message>
        <source>Every parameter has the experiment&apos;s default</source>
        <translation>Jeder Parameter hat die Voreinstellung des Experiments</translation>
    </message>
    <message>
        <source>+%1 more</source>
        <translation>+%1 weitere</translation>
    </message>
    <message>
        <source>1 parameter differs</source>
        <translation>1 Parameter weicht ab</translation>
    </message>
    <message>
        <source>%1 parameters differ</source>
        <translation>%1 Parameter weichen ab</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#d35400;&apos;&gt;●&lt;/span&gt; &lt;b&gt;%1&lt;/b&gt; from %2&apos;s defaults: %3 (&lt;a href=&apos;list&apos;&gt;list&lt;/a&gt;)</source>
        <translation>&lt;span style=&apos;color:#d35400;&apos;&gt;●&lt;/span&gt; &lt;b&gt;%1&lt;/b&gt; von den Voreinstellungen von %2: %3 (&lt;a href=&apos;list&apos;&gt;Liste&lt;/a&gt;)</translation>
    </message>
    <message>
        <source>Differs from %1&apos;s defaults</source>
        <translation>Abweichend von den Voreinstellungen von %1</translation>
    </message>
    <message>
        <source>%1 %2 (now %3)</source>
        <translation>%1 %2 (jetzt %3)</translation>
    </message>
    <message>
        <source>Restore the value changed on %1?</source>
        <translation>Den in %1 geänderten Wert wiederherstellen?</translation>
    </message>
    <message>
        <source>Restore the %1 values changed on %2?</source>
        <translation>Die %1 in %2 geänderten Werte wiederherstellen?</translation>
    </message>
    <message>
        <source>The experiment started from its own parameters; these values from before are not applied unless restored.</source>
        <translation>Das Experiment beginnt mit seinen eigenen Parametern; diese früheren Werte gelten erst, wenn sie wiederhergestellt werden.</translation>
    </message>
    <message>
        <source>A rig runs in real time (1x); the speed applies to the simulation only</source>
        <translation>Ein Prüfstand läuft in Echtzeit (1x); die Geschwindigkeit gilt nur für die Simulation</translation>
    </message>
    <message>
        <source>Simulated seconds per wall second</source>
        <translation>Simulierte Sekunden je Sekunde Echtzeit</translation>
    </message>
    <message>
        <source>Run &gt; Commission twin… computes the twin&apos;s alarm thresholds from clean runs on this rig</source>
        <translation>Lauf &gt; Zwilling in Betrieb nehmen… berechnet die Alarmschwellen des Zwillings aus sauberen Läufen auf diesem Prüfstand</translation>
    </message>
    <message>
        <source>on failure: stop the run</source>
        <translation>bei Fehler: Lauf beenden</translation>
    </message>
    <message>
        <source>on failure: continue unrecorded</source>
        <translation>bei Fehler: ohne Aufzeichnung weiter</translation>
    </message>
    <message>
        <source>Every rig run is recorded. If the recording fails (a full disk, an I/O error), stop ends the run at once through a safety trip (valve to safe); continue lets the run go on unrecorded with a warning banner. Saved with the setup (recording.on_failure).</source>
        <translation>Jeder Lauf am Prüfstand wird aufgezeichnet. Schlägt die Aufzeichnung fehl (volle Platte, E/A-Fehler), beendet „bei Fehler: Lauf beenden“ den Lauf sofort über eine Sicherheitsabschaltung (Ventil in sichere Stellung); „bei Fehler: ohne Aufzeichnung weiter“ lässt den Lauf mit einem Warnbanner weiterlaufen. Wird mit dem Setup gespeichert (recording.on_failure).</translation>
    </message>
    <message>
        <source>Recording</source>
        <translation>Aufzeichnung</translation>
    </message>
</context>
<context>
    <name>ehss::ui::StatusView</name>
    <message>
        <source> · map %1 · timeout %2 ms · unit %3</source>
        <translation> · Karte %1 · Zeitlimit %2 ms · Unit %3</translation>
    </message>
    <message>
        <source>built-in</source>
        <translation>eingebaut</translation>
    </message>
    <message>
        <source>from map</source>
        <translation>aus der Karte</translation>
    </message>
    <message>
        <source>backend: %1</source>
        <translation>Backend: %1</translation>
    </message>
    <message>
        <source>review %1</source>
        <translation>Ansicht %1</translation>
    </message>
    <message>
        <source>ready</source>
        <translation>bereit</translation>
    </message>
    <message>
        <source>TRIPPED: %1</source>
        <translation>AUSGELÖST: %1</translation>
    </message>
    <message>
        <source>state: %1</source>
        <translation>Zustand: %1</translation>
    </message>
    <message>
        <source>t = %1 / %2 s</source>
        <translation>t = %1 / %2 s</translation>
    </message>
    <message>
        <source>RTF %1x</source>
        <translation>RTF %1x</translation>
    </message>
    <message>
        <source>ticks %1 · skipped %2 · slips %3 · overruns %4</source>
        <translation>Takte %1 · übersprungen %2 · Verzüge %3 · Überläufe %4</translation>
    </message>
    <message>
        <source> · late p50 %1 p99 %2 p99.9 %3 max %4</source>
        <translation> · Verspätung p50 %1 p99 %2 p99.9 %3 max %4</translation>
    </message>
    <message>
        <source> · drops %1</source>
        <translation> · verworfen %1</translation>
    </message>
    <message>
        <source> · FIFO</source>
        <translation> · FIFO</translation>
    </message>
    <message>
        <source> · FIFO refused (errno %1)</source>
        <translation> · FIFO verweigert (errno %1)</translation>
    </message>
    <message>
        <source>Real-time priority refused (%1): the 1 kHz loop competes with the desktop and may trip on overload. Grant this user rtprio 80 and memlock unlimited (/etc/security/limits.conf) or run with CAP_SYS_NICE and CAP_IPC_LOCK.</source>
        <translation>Echtzeitpriorität verweigert (%1): die 1-kHz-Schleife konkurriert mit dem Desktop und kann wegen Überlast auslösen. Diesem Benutzer rtprio 80 und memlock unlimited gewähren (/etc/security/limits.conf) oder mit CAP_SYS_NICE und CAP_IPC_LOCK starten.</translation>
    </message>
    <message>
        <source>real-time priority refused (%1); memory lock %2</source>
        <translation>Echtzeitpriorität verweigert (%1); Speichersperre %2</translation>
    </message>
    <message>
        <source>granted</source>
        <translation>gewährt</translation>
    </message>
    <message>
        <source>refused (%1)</source>
        <translation>verweigert (%1)</translation>
    </message>
    <message>
        <source> · modbus %1 transactions, %2 failed, %3 re-read, round trip p50 %4 p99 %5 max %6</source>
        <translation> · Modbus %1 Transaktionen, %2 fehlgeschlagen, %3 neu gelesen, Umlaufzeit p50 %4 p99 %5 max %6</translation>
    </message>
</context>
<context>
    <name>ehss::ui::SweepLoader</name>
    <message>
        <source>Run in progress</source>
        <translation>Lauf aktiv</translation>
    </message>
    <message>
        <source>Stop the live run before loading a sweep point.</source>
        <translation>Den laufenden Lauf beenden, bevor ein Studienpunkt geladen wird.</translation>
    </message>
    <message>
        <source>a sweep point is loading; try again when it is shown</source>
        <translation>ein Studienpunkt wird geladen; erneut versuchen, sobald er angezeigt wird</translation>
    </message>
    <message>
        <source>Loading sweep point %1 ...</source>
        <translation>Lade Studienpunkt %1 ...</translation>
    </message>
    <message>
        <source>Sweep point</source>
        <translation>Studienpunkt</translation>
    </message>
    <message>
        <source>loaded sweep run %1%2</source>
        <translation>Studienlauf %1%2 geladen</translation>
    </message>
    <message>
        <source> as overlay</source>
        <translation> als Überlagerung</translation>
    </message>
</context>
<context>
    <name>ehss::ui::Translations</name>
    <message>
        <source>no translation for language &apos;%1&apos; (available: %2); using English</source>
        <translation>keine Übersetzung für die Sprache &apos;%1&apos; (verfügbar: %2); Englisch wird verwendet</translation>
    </message>
    <message>
        <source>Qt&apos;s own translation qtbase_%1.qm is not in &apos;%2&apos;; Qt&apos;s standard buttons and dialogs stay in English</source>
        <translation>Qts eigene Übersetzung qtbase_%1.qm liegt nicht in &apos;%2&apos;; Qts Standardschaltflächen und -dialoge bleiben auf Englisch (English)</translation>
    </message>
</context>
<context>
    <name>ehss::ui::TripDisplay</name>
    <message>
        <source>Approach: %1</source>
        <translation>Anfahrt: %1</translation>
    </message>
    <message>
        <source>Paused on the rig: the loop keeps running and holds the actuator where the reference stopped. Resume (F5) continues the experiment.</source>
        <translation>Auf dem Prüfstand angehalten: der Regelkreis läuft weiter und hält den Antrieb dort, wo der Sollwert stehen blieb. Fortsetzen (F5) setzt das Experiment fort.</translation>
    </message>
    <message>
        <source>%1 (shadow twin, %2 s before the trip)</source>
        <translation>%1 (Schattenzwilling, %2 s vor der Auslösung)</translation>
    </message>
    <message>
        <source>SAFETY TRIP: %1</source>
        <translation>SICHERHEITSAUSLÖSUNG: %1</translation>
    </message>
    <message>
        <source>%1 residual (%2) above its threshold from t = %7 s: moving RMS %3 %4, threshold %5 %4, mean %6 %4: %8</source>
        <translation>Residuum %1 (%2) über seiner Schwelle ab t = %7 s: gleitender Effektivwert %3 %4, Schwelle %5 %4, Mittelwert %6 %4: %8</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>twin warning: %1 residual at t = %2 s: %3</source>
        <translation>Warnung des Zwillings: Residuum %1 bei t = %2 s: %3</translation>
    </message>
    <message>
        <source>TRIPPED (%1): the run has ended; every figure covers t = 0 - %2 s of the planned %3 s, the same interval for every supply.</source>
        <translation>ABGESCHALTET (%1): der Lauf ist zu Ende; jede Zahl deckt t = 0 - %2 s der geplanten %3 s ab, dasselbe Intervall für jede Versorgung.</translation>
    </message>
    <message>
        <source>shadow twin %1</source>
        <translation>Schattenzwilling %1</translation>
    </message>
    <message>
        <source>twin uncommissioned: built-in thresholds</source>
        <translation>Zwilling nicht in Betrieb genommen: eingebaute Schwellen</translation>
    </message>
    <message>
        <source>The shadow twin %1. Run &gt; Commission twin… after clean runs on this rig.</source>
        <translation>Der Schattenzwilling: %1. Nach sauberen Läufen auf diesem Prüfstand: Lauf &gt; Zwilling in Betrieb nehmen….</translation>
    </message>
    <message>
        <source> (uncommissioned twin: built-in thresholds)</source>
        <translation> (Zwilling nicht in Betrieb genommen: eingebaute Schwellen)</translation>
    </message>
    <message>
        <source> (uncommissioned)</source>
        <translation> (nicht in Betrieb genommen)</translation>
    </message>
    <message>
        <source>WARNING: %1</source>
        <translation>WARNUNG: %1</translation>
    </message>
</context>
<context>
    <name>ehss::ui::TuningPanel</name>
    <message>
        <source>
slider: logarithmic</source>
        <translation>
Schieberegler: logarithmisch</translation>
    </message>
    <message>
        <source>Changes take effect at the next control tick and are logged with the run.</source>
        <translation>Änderungen wirken ab dem nächsten Regeltakt und werden mit dem Lauf protokolliert.</translation>
    </message>
    <message>
        <source>Parameter</source>
        <translation>Parameter</translation>
    </message>
    <message>
        <source>Value</source>
        <translation>Wert</translation>
    </message>
    <message>
        <source>Unit</source>
        <translation>Einheit</translation>
    </message>
    <message>
        <source>Range (SI)</source>
        <translation>Bereich (SI)</translation>
    </message>
    <message>
        <source>Every parameter (values in the display unit). Edit a value to change it.</source>
        <translation>Alle Parameter (Werte in der Anzeigeeinheit). Einen Wert bearbeiten, um ihn zu ändern.</translation>
    </message>
    <message>
        <source>unknown parameter &apos;%1&apos;</source>
        <translation>unbekannter Parameter &apos;%1&apos;</translation>
    </message>
    <message>
        <source>%1: &apos;%2&apos; is not a number; allowed %3 (shown in %4)</source>
        <translation>%1: &apos;%2&apos; ist keine Zahl; erlaubt %3 (angezeigt in %4)</translation>
    </message>
    <message>
        <source> (shown in %1: %2 x SI)</source>
        <translation> (angezeigt in %1: %2 x SI)</translation>
    </message>
    <message>
        <source>Restore default</source>
        <translation>Auf Voreinstellung</translation>
    </message>
    <message>
        <source>Restore all defaults</source>
        <translation>Alle auf Voreinstellung</translation>
    </message>
    <message>
        <source>Every parameter back to the experiment&apos;s default (logged as edits; structural parameters stay during a run)</source>
        <translation>Alle Parameter zurück auf die Voreinstellung des Experiments (als Änderungen protokolliert; strukturelle Parameter bleiben während eines Laufs)</translation>
    </message>
    <message>
        <source>Restore default (%1 %2)</source>
        <translation>Voreinstellung wiederherstellen (%1 %2)</translation>
    </message>
    <message>
        <source>Restore default of %1 (%2 %3)</source>
        <translation>Voreinstellung von %1 wiederherstellen (%2 %3)</translation>
    </message>
    <message>
        <source>Restore all defaults…</source>
        <translation>Alle auf Voreinstellung…</translation>
    </message>
    <message>
        <source>Every parameter that may change now is at its default already.</source>
        <translation>Jeder Parameter, der sich jetzt ändern darf, steht bereits auf seiner Voreinstellung.</translation>
    </message>
    <message>
        <source>Restore</source>
        <translation>Zurücksetzen</translation>
    </message>
    <message>
        <source>not applied: %1</source>
        <translation>nicht übernommen: %1</translation>
    </message>
</context>
<context>
    <name>ehss::ui::TwinCommissioning</name>
    <message>
        <source>commissioned in ehss-lab: </source>
        <translation>in ehss-lab in Betrieb genommen: </translation>
    </message>
    <message>
        <source>uncommissioned: built-in thresholds, which fit only a rig that is the model</source>
        <translation>nicht in Betrieb genommen: eingebaute Schwellen, die nur zu einem Prüfstand passen, der das Modell ist</translation>
    </message>
    <message numerus="yes">
        <source>commissioned on %n clean run(s), factor %1%2</source>
        <translation>
            <numerusform>in Betrieb genommen auf %n sauberen Lauf, Faktor %1%2</numerusform>
            <numerusform>in Betrieb genommen auf %n sauberen Läufen, Faktor %1%2</numerusform>
        </translation>
    </message>
    <message>
        <source>, %1</source>
        <translation>, %1</translation>
    </message>
    <message>
        <source>Commission the shadow twin</source>
        <translation>Den Schattenzwilling in Betrieb nehmen</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;&lt;br&gt;The twin&apos;s alarm thresholds from clean runs on this rig: each signal&apos;s threshold is the factor times the largest moving RMS its residual reached over the ticked runs (the computation of &lt;tt&gt;ehss-cli twin-baseline&lt;/tt&gt;). Kept for this rig and saved with its setup; every run on it uses them. Now: %2.</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;&lt;br&gt;Die Alarmschwellen des Zwillings aus sauberen Läufen auf diesem Prüfstand: die Schwelle jedes Signals ist der Faktor mal dem größten gleitenden Effektivwert, den sein Residuum in den angehakten Läufen erreichte (die Berechnung von &lt;tt&gt;ehss-cli twin-baseline&lt;/tt&gt;). Für diesen Prüfstand behalten und mit seinem Setup gespeichert; jeder Lauf auf ihm verwendet sie. Jetzt: %2.</translation>
    </message>
    <message>
        <source>Run</source>
        <translation>Lauf</translation>
    </message>
    <message>
        <source>Experiment</source>
        <translation>Experiment</translation>
    </message>
    <message>
        <source>Length</source>
        <translation>Dauer</translation>
    </message>
    <message>
        <source>State</source>
        <translation>Zustand</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>recording missing</source>
        <translation>Aufzeichnung fehlt</translation>
    </message>
    <message>
        <source>tripped</source>
        <translation>abgeschaltet</translation>
    </message>
    <message>
        <source>incomplete</source>
        <translation>unvollständig</translation>
    </message>
    <message>
        <source>clean</source>
        <translation>sauber</translation>
    </message>
    <message>
        <source>Recorded runs on this rig (tick the clean ones):</source>
        <translation>Aufgezeichnete Läufe auf diesem Prüfstand (die sauberen anhaken):</translation>
    </message>
    <message>
        <source>Threshold = factor x the clean runs&apos; largest moving RMS (at least the floor); allowed [%1, %2]: below 1 a threshold is under the clean runs&apos; own level</source>
        <translation>Schwelle = Faktor x größter gleitender Effektivwert der sauberen Läufe (mindestens die Untergrenze); erlaubt [%1, %2]: unter 1 liegt eine Schwelle unter dem eigenen Niveau der sauberen Läufe</translation>
    </message>
    <message>
        <source>Factor</source>
        <translation>Faktor</translation>
    </message>
    <message>
        <source>Largest moving RMS</source>
        <translation>Größter gleitender Effektivwert</translation>
    </message>
    <message>
        <source>Threshold</source>
        <translation>Schwelle</translation>
    </message>
    <message>
        <source>Built-in</source>
        <translation>Eingebaut</translation>
    </message>
    <message>
        <source>Unit</source>
        <translation>Einheit</translation>
    </message>
    <message>
        <source>r_%1</source>
        <translation>r_%1</translation>
    </message>
    <message>
        <source>Compute</source>
        <translation>Berechnen</translation>
    </message>
    <message>
        <source>Keep for this rig</source>
        <translation>Für diesen Prüfstand behalten</translation>
    </message>
    <message>
        <source>Forget (built-in thresholds)</source>
        <translation>Verwerfen (eingebaute Schwellen)</translation>
    </message>
    <message>
        <source>Tick at least one clean run recorded on this rig (record one first: every rig run is recorded).</source>
        <translation>Mindestens einen sauberen, auf diesem Prüfstand aufgezeichneten Lauf anhaken (zuerst einen aufzeichnen: jeder Prüfstandslauf wird aufgezeichnet).</translation>
    </message>
    <message>
        <source>Not computed: %1</source>
        <translation>Nicht berechnet: %1</translation>
    </message>
    <message numerus="yes">
        <source>Computed from %n run(s), %1 rows judged. Keep it to use it for this rig.</source>
        <translation>
            <numerusform>Aus %n Lauf berechnet, %1 Zeilen bewertet. Behalten, um sie für diesen Prüfstand zu verwenden.</numerusform>
            <numerusform>Aus %n Läufen berechnet, %1 Zeilen bewertet. Behalten, um sie für diesen Prüfstand zu verwenden.</numerusform>
        </translation>
    </message>
    <message>
        <source>twin %1 (%2)</source>
        <translation>Zwilling %1 (%2)</translation>
    </message>
    <message>
        <source>twin baseline of %1 forgotten: %2</source>
        <translation>Zwillingsbasis von %1 verworfen: %2</translation>
    </message>
</context>
</TS>
